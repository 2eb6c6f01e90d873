find_package(GTest REQUIRED)
include(GoogleTest)

# Deliberately broken plugins for the loader tests, kept out of the real
# plugin folder.
set(INCAL_BAD_PLUGIN_DIR "${CMAKE_CURRENT_BINARY_DIR}/bad-plugins")
set(INCAL_CRASH_PLUGIN_DIR "${CMAKE_CURRENT_BINARY_DIR}/crash-plugins")
foreach(bad badabi noentry nullentry nullname crash)
  set(dir "${INCAL_BAD_PLUGIN_DIR}")
  if(bad STREQUAL "badabi")
    set(src plugins/bad_abi_plugin.cc)
  elseif(bad STREQUAL "noentry")
    set(src plugins/no_entry_plugin.cc)
  elseif(bad STREQUAL "nullentry")
    set(src plugins/null_entry_plugin.cc)
  elseif(bad STREQUAL "nullname")
    set(src plugins/null_name_plugin.cc)
  else()
    # Kept apart: opening it in-process kills the process, by design.
    set(src plugins/crash_plugin.cc)
    set(dir "${INCAL_CRASH_PLUGIN_DIR}")
  endif()
  add_library(incal_test_${bad} MODULE ${src})
  set_target_properties(incal_test_${bad} PROPERTIES PREFIX "" OUTPUT_NAME "incal_model_${bad}"
                        LIBRARY_OUTPUT_DIRECTORY "${dir}")
  target_include_directories(incal_test_${bad} PRIVATE "${INCAL_SDK_INCLUDE_DIR}")
endforeach()

# Test-only model plugins (kept out of the real plugin folder).
set(INCAL_TEST_PLUGIN_DIR "${CMAKE_CURRENT_BINARY_DIR}/test-plugins")
add_library(incal_test_gravity_only MODULE plugins/gravity_only_plugin.cc)
set_target_properties(incal_test_gravity_only PROPERTIES PREFIX "" OUTPUT_NAME "incal_model_test-gravity-only"
                      LIBRARY_OUTPUT_DIRECTORY "${INCAL_TEST_PLUGIN_DIR}" CXX_VISIBILITY_PRESET hidden)
target_include_directories(incal_test_gravity_only PRIVATE "${INCAL_SDK_INCLUDE_DIR}" "${INCAL_CERES_INCLUDE_DIR}")
target_link_libraries(incal_test_gravity_only PRIVATE Eigen3::Eigen)
add_library(incal_test_biased_linear21 MODULE plugins/biased_linear21_plugin.cc)
set_target_properties(incal_test_biased_linear21 PROPERTIES PREFIX "" OUTPUT_NAME "incal_model_test-biased-linear21"
                      LIBRARY_OUTPUT_DIRECTORY "${INCAL_TEST_PLUGIN_DIR}" CXX_VISIBILITY_PRESET hidden)
target_include_directories(incal_test_biased_linear21 PRIVATE "${INCAL_SDK_INCLUDE_DIR}" "${INCAL_CERES_INCLUDE_DIR}")
target_link_libraries(incal_test_biased_linear21 PRIVATE Eigen3::Eigen)
add_library(incal_test_abi_2_0 MODULE plugins/abi_2_0_plugin.cc)
set_target_properties(incal_test_abi_2_0 PROPERTIES PREFIX "" OUTPUT_NAME "incal_model_test-abi-2-0"
                      LIBRARY_OUTPUT_DIRECTORY "${INCAL_TEST_PLUGIN_DIR}" CXX_VISIBILITY_PRESET hidden)
target_include_directories(incal_test_abi_2_0 PRIVATE "${INCAL_SDK_INCLUDE_DIR}" "${INCAL_CERES_INCLUDE_DIR}")
target_link_libraries(incal_test_abi_2_0 PRIVATE Eigen3::Eigen)

add_executable(incal_tests
  axes_test.cc
  apply_stream_test.cc
  bad_input_catalogue_test.cc
  batch_test.cc
  bench_test.cc
  bundled_example_test.cc
  certificate_test.cc
  cli_test.cc
  coefficients_file_test.cc
  compare_test.cc
  design_test.cc
  export_test.cc
  history_test.cc
  html_report_test.cc
  concurrency_test.cc
  fit_test.cc
  gauss_newton_test.cc
  imu_tk_xsens_test.cc
  invariant_test.cc
  json_reader_test.cc
  json_writer_test.cc
  geometry_test.cc
  least_squares_problem_test.cc
  linear21_test.cc
  model_conformance_test.cc
  normal_form_test.cc
  number_text_test.cc
  output_set_test.cc
  plugin_loader_test.cc
  plugin_sdk_test.cc
  polynomial_test.cc
  rate_integration_test.cc
  gyro_test.cc
  reference_estimate_test.cc
  robust_objective_test.cc
  sha256_test.cc
  single_triad_test.cc
  station_columns_test.cc
  validation_test.cc
  solver_conformance_test.cc
  static_intervals_test.cc
  strategy_test.cc
  temperature_cli_test.cc
  weak_coefficients_test.cc
  worker_pool_test.cc)
target_link_libraries(incal_tests PRIVATE incal_core GTest::gtest_main)
# The SDK's model glue (plugin_sdk_test.cc) is header-only on ceres/jet.h.
target_include_directories(incal_tests PRIVATE "${INCAL_CERES_INCLUDE_DIR}")
target_compile_definitions(incal_tests PRIVATE
  INCAL_BUILD_PLUGIN_DIR="${INCAL_PLUGIN_OUTPUT_DIR}"
  INCAL_BAD_PLUGIN_DIR="${INCAL_BAD_PLUGIN_DIR}"
  INCAL_CRASH_PLUGIN_DIR="${INCAL_CRASH_PLUGIN_DIR}"
  INCAL_TEST_PLUGIN_DIR="${INCAL_TEST_PLUGIN_DIR}"
  INCAL_CLI_PATH="$<TARGET_FILE:incal>"
  INCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  INCAL_VERSION_FOR_TESTS="${PROJECT_VERSION}")
add_dependencies(incal_tests incal incal_model_linear21 incal_model_full-matrix incal_model_polynomial incal_solver_gauss-newton incal_test_badabi incal_test_noentry incal_test_nullentry incal_test_nullname incal_test_crash incal_test_gravity_only incal_test_biased_linear21 incal_test_abi_2_0)
gtest_discover_tests(incal_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# core/ must not link Ceres or Ipopt: checked on the built library
# and executable.
add_test(NAME CoreLinksNeitherCeresNorIpopt
  COMMAND ${CMAKE_COMMAND} -DCORE_LIB=$<TARGET_FILE:incal_core> -DCLI=$<TARGET_FILE:incal>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/core_link_check.cmake)

# An installed incal finds its plugins with no environment set.
add_test(NAME InstalledIncalFindsItsPlugins
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)

foreach(solver ceres-lm ipopt)
  if(TARGET incal_solver_${solver})
    add_dependencies(incal_tests incal_solver_${solver})
  endif()
endforeach()

# A model plugin built outside the tree against the installed SDK is loaded
# and fitted by the installed incal.
add_test(NAME ExamplePluginBuildsAgainstInstalledSdk
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -DGENERATOR=${CMAKE_GENERATOR} -DTESTS_BIN=$<TARGET_FILE:incal_tests>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk_example_check.cmake)

# README's library example, as shown there, fits the bundled example.
add_test(NAME LibraryExampleFitsTheExample
  COMMAND $<TARGET_FILE:incal_library_example> "${PROJECT_SOURCE_DIR}/configs/fit.yaml"
          "${CMAKE_CURRENT_BINARY_DIR}/library-example-out")
set_tests_properties(LibraryExampleFitsTheExample PROPERTIES PASS_REGULAR_EXPRESSION "^converged: .*, 21 coefficients")

# core's layers include only downwards, plugins see the SDK alone, and each
# source sits beside its header (docs/architecture.md).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME ArchitectureLayers COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py"
                                           "${PROJECT_SOURCE_DIR}")
endif()
