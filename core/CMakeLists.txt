# incal_core: geometry, datasets, configs, plugin loading, objectives, fits
# and outputs. Links Eigen, yaml-cpp and the dynamic loader only: never Ceres
# or Ipopt (tests/core_link_test checks this).
add_library(incal_core STATIC
  src/apply.cc
  src/axes.cc
  src/batch.cc
  src/bench.cc
  src/bench_config.cc
  src/bench_outputs.cc
  src/batch_config.cc
  src/batch_summary.cc
  src/coefficient_units.cc
  src/coefficients_file.cc
  src/compare.cc
  src/compare_config.cc
  src/compare_outputs.cc
  src/compare_report_html.cc
  src/coverage.cc
  src/covariance.cc
  src/csv_text.cc
  src/dataset.cc
  src/deferred_sync.cc
  src/fit.cc
  src/fit_config.cc
  src/fit_outputs.cc
  src/fit_report_html.cc
  src/html_page.cc
  src/fit_parameters.cc
  src/fault_injection.cc
  src/fit_types.cc
  src/input_file.cc
  src/geometry.cc
  src/json_writer.cc
  src/number_text.cc
  src/ordered_blocks.cc
  src/least_squares_problem.cc
  src/model.cc
  src/normal_equations_kernel.cc
  src/output_set.cc
  src/plausibility.cc
  src/plugin_options.cc
  src/plugin_registry.cc
  src/reference_objective.cc
  src/invariant_objective.cc
  src/invariant_start.cc
  src/invariant_gauge.cc
  src/static_intervals.cc
  src/static_fit.cc
  src/robust_objective.cc
  src/robust_covariance.cc
  src/simulate.cc
  src/simulate_config.cc
  src/signalled_worker.cc
  src/sha256.cc
  src/station_columns.cc
  src/station_results.cc
  src/solver.cc
  src/stand_directions.cc
  src/statistics.cc
  src/text_match.cc
  src/utf8.cc
  src/weak_coefficients.cc
  src/worker_pool.cc
  src/stepwise.cc
  src/svg_plot.cc
  src/validation.cc
  src/yaml_util.cc)
configure_file(version.h.in "${CMAKE_CURRENT_BINARY_DIR}/generated/incal/version.h" @ONLY)
target_include_directories(incal_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(incal_core PUBLIC Eigen3::Eigen yaml-cpp ${CMAKE_DL_LIBS})
target_compile_definitions(incal_core PRIVATE
  INCAL_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${INCAL_PLUGIN_SUBDIR}")

# The plugin SDK: the C ABI and the header-only C++ helpers.
install(FILES
  include/incal/plugin_abi.h
  include/incal/sdk_options.h
  include/incal/model_sdk.h
  include/incal/solver_sdk.h
  DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/incal")
