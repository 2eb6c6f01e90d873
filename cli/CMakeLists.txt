add_executable(incal
  main.cc
  args.cc
  cmd_apply.cc
  cmd_export.cc
  cmd_history.cc
  cmd_batch.cc
  cmd_bench.cc
  cmd_compare.cc
  cmd_design.cc
  cmd_fit.cc
  cmd_plugins.cc
  cmd_simulate.cc
  progress_throttle.cc)
target_link_libraries(incal PRIVATE incal_core)
install(TARGETS incal RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
