add_executable(incal_benchmarks fit_benchmark.cc)
target_link_libraries(incal_benchmarks PRIVATE incal_core benchmark::benchmark)
target_compile_definitions(incal_benchmarks PRIVATE INCAL_BUILD_PLUGIN_DIR="${INCAL_PLUGIN_OUTPUT_DIR}"
                           INCAL_SHIPPED_DESIGN="${PROJECT_SOURCE_DIR}/configs/design.yaml"
                           INCAL_EXAMPLE_STAND="${PROJECT_SOURCE_DIR}/data/example/stand.csv"
                           INCAL_XSENS_GYRO_CONFIG="${PROJECT_SOURCE_DIR}/configs/imu_tk_xsens_gyro.yaml")
add_dependencies(incal_benchmarks incal_model_linear21 incal_model_full-matrix incal_model_polynomial incal_solver_gauss-newton)
install(TARGETS incal_benchmarks RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Stage timings of an end-to-end fit (a plain program: it prints a table).
add_executable(incal_pipeline_bench pipeline_bench.cc)
target_link_libraries(incal_pipeline_bench PRIVATE incal_core)
target_compile_definitions(incal_pipeline_bench PRIVATE INCAL_BUILD_PLUGIN_DIR="${INCAL_PLUGIN_OUTPUT_DIR}")
add_dependencies(incal_pipeline_bench incal_model_linear21 incal_solver_gauss-newton)
