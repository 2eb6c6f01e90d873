# incal_core: the library, in layers (docs/architecture.md), each a folder
# whose sources sit beside their headers; a layer includes only the layers
# below it (tests/architecture_check.py checks every include). Links Eigen,
# yaml-cpp and the dynamic loader only: never Ceres or Ipopt (the test
# CoreLinksNeitherCeresNorIpopt checks this).
set(INCAL_CORE_LAYERS base io geometry data plugin_host problem fit outputs certificate history jobs export PARENT_SCOPE)
add_library(incal_core STATIC
  # base: text, numbers, JSON, hashing, threads
  base/csv_text.cc
  base/json_reader.cc
  base/json_writer.cc
  base/number_text.cc
  base/ordered_blocks.cc
  base/sha256.cc
  base/text_join.cc
  base/text_match.cc
  base/utf8.cc
  base/warnings.cc
  base/worker_pool.cc
  # io: input files, YAML, atomic output sets
  io/deferred_sync.cc
  io/fault_injection.cc
  io/input_file.cc
  io/output_set.cc
  io/paths.cc
  io/signalled_worker.cc
  io/yaml_util.cc
  # geometry: frames, angles, statistics
  geometry/axes.cc
  geometry/earth_rate.cc
  geometry/geometry.cc
  geometry/rate_integration.cc
  geometry/statistics.cc
  # data: datasets, still intervals, plausibility
  data/dataset.cc
  data/plausibility.cc
  data/stand_directions.cc
  data/static_intervals.cc
  data/triad.cc
  # plugin_host: loading plugins, the model and solver wrappers
  plugin_host/coefficient_types.cc
  plugin_host/coefficient_units.cc
  plugin_host/model.cc
  plugin_host/normal_form.cc
  plugin_host/plugin_options.cc
  plugin_host/plugin_registry.cc
  plugin_host/solver.cc
  # problem: objectives, the least-squares problem, covariance
  problem/covariance.cc
  problem/invariant_objective.cc
  problem/least_squares_problem.cc
  problem/rate_motion_problem.cc
  problem/normal_equations_kernel.cc
  problem/objective.cc
  problem/objective_spec.cc
  problem/reference_objective.cc
  problem/robust_covariance.cc
  problem/robust_objective.cc
  # fit: the fit config, the fit and its stages
  fit/fit.cc
  fit/fit_config.cc
  fit/fit_parameters.cc
  fit/fit_stages.cc
  fit/fit_types.cc
  fit/invariant_gauge.cc
  fit/invariant_start.cc
  fit/rate_series_covariance.cc
  fit/rate_series_fit.cc
  fit/static_fit.cc
  fit/station_results.cc
  fit/stepwise.cc
  fit/validation.cc
  fit/weak_coefficients.cc
  # outputs: coefficients.yaml, report.json, stations.csv, report.html
  outputs/rate_series_outputs.cc
  outputs/coefficients_file.cc
  outputs/fit_outputs.cc
  outputs/fit_report_html.cc
  outputs/fit_summary_text.cc
  outputs/html_page.cc
  outputs/station_columns.cc
  outputs/svg_plot.cc
  # certificate: residual sensor errors against a tool code, survey uncertainty
  certificate/certificate.cc
  certificate/certificate_html.cc
  certificate/certificate_pdf.cc
  certificate/certificate_json.cc
  certificate/propagation.cc
  certificate/residual_terms.cc
  certificate/sensor_terms.cc
  certificate/tool_code.cc
  # jobs: apply, simulate, compare, batch, bench, design
  jobs/invert_triad.cc
  jobs/tumble_series.cc
  jobs/apply.cc
  jobs/batch.cc
  jobs/batch_config.cc
  jobs/batch_summary.cc
  jobs/bench.cc
  jobs/bench_config.cc
  jobs/bench_outputs.cc
  jobs/compare.cc
  jobs/compare_config.cc
  jobs/compare_outputs.cc
  jobs/compare_report_html.cc
  jobs/coverage.cc
  jobs/design.cc
  jobs/design_config.cc
  jobs/design_outputs.cc
  jobs/optimal_design.cc
  jobs/rank_column.cc
  jobs/run_status.cc
  jobs/significance.cc
  jobs/simulate.cc
  jobs/simulate_config.cc
  jobs/stand_information.cc
  jobs/stand_route.cc
  # history: the calibration history database and drift
  history/calibration_record.cc
  history/drift.cc
  history/fleet_spread.cc
  history/history_db.cc
  history/history_outputs.cc
  history/history_recorder.cc
  history/record_of_fit.cc
  # export: the calibration in other programs' forms (C, json, imu_tk, ArduPilot, csv)
  export/affine_form.cc
  export/c_export.cc
  export/data_exports.cc
  export/export.cc
  export/export_source.cc
  export/peer_exports.cc
)
configure_file(version.h.in "${CMAKE_CURRENT_BINARY_DIR}/generated/incal/version.h" @ONLY)
# Includes name a layer's folder ("fit/fit.h"); the SDK keeps its install path ("incal/plugin_abi.h").
target_include_directories(incal_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/sdk>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(SQLite3 REQUIRED)  # the calibration history (history/)
target_link_libraries(incal_core PUBLIC Eigen3::Eigen yaml-cpp SQLite::SQLite3 ${CMAKE_DL_LIBS})
target_compile_definitions(incal_core PRIVATE
  INCAL_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${INCAL_PLUGIN_SUBDIR}")

# The plugin SDK (core/sdk/incal/): the C ABI and the header-only C++ helpers.
set(INCAL_SDK_HEADERS plugin_abi.h sdk_options.h model_sdk.h solver_sdk.h)
list(TRANSFORM INCAL_SDK_HEADERS PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/sdk/incal/" OUTPUT_VARIABLE _sdk_files)
install(FILES ${_sdk_files} DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/incal")
