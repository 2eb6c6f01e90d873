# The README's library example, built in this tree and run by a test.
add_executable(incal_library_example fit_example.cc)
target_link_libraries(incal_library_example PRIVATE incal_core)
