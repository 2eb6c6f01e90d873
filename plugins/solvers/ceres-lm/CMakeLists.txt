# The only target in the tree that links the Ceres library.
incal_add_solver_plugin(ceres-lm ceres_lm.cc)
target_link_libraries(incal_solver_ceres-lm PRIVATE Ceres::ceres)
