add_subdirectory(models/linear21)
add_subdirectory(solvers/gauss-newton)
