# The only target in the tree that links Ipopt.
incal_add_solver_plugin(ipopt ipopt_solver.cc)
target_link_libraries(incal_solver_ipopt PRIVATE PkgConfig::IPOPT)
