incal_add_solver_plugin(gauss-newton gauss_newton.cc)
