# The Python API (docs/python.md): the incal package, a thin layer over the
# library built with pybind11 when Debian's pybind11-dev and python3-dev are
# there. Not in sanitizer builds: an instrumented module cannot be loaded
# into an uninstrumented interpreter.
if(INCAL_SANITIZE)
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, where numpy and pandas are
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND OR NOT Python3_FOUND)
  message(STATUS "pybind11 or the Python headers not found: the Python API is not built")
  return()
endif()

set(INCAL_PYTHON_DIR "${PROJECT_BINARY_DIR}/python")
# NO_EXTRAS: no link-time optimisation (it would only slow the build down);
# hidden symbols as pybind11 asks.
pybind11_add_module(_incal MODULE NO_EXTRAS incal_module.cc)
target_link_libraries(_incal PRIVATE incal_core)
set_target_properties(_incal PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${INCAL_PYTHON_DIR}/incal"
                                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# The package beside the module, in the build tree as in the install tree.
configure_file(incal/__init__.py "${INCAL_PYTHON_DIR}/incal/__init__.py" COPYONLY)
add_dependencies(_incal incal_model_linear21 incal_model_full-matrix incal_model_polynomial incal_solver_gauss-newton)

# <prefix>/lib/python3/dist-packages/incal: run with that folder's parent on PYTHONPATH.
set(INCAL_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/incal")
install(TARGETS _incal LIBRARY DESTINATION "${INCAL_PYTHON_INSTALL_DIR}")
install(FILES incal/__init__.py DESTINATION "${INCAL_PYTHON_INSTALL_DIR}")

if(INCAL_BUILD_TESTS)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest, pandas, numpy"
                  RESULT_VARIABLE have_test_modules OUTPUT_QUIET ERROR_QUIET)
  if(have_test_modules EQUAL 0)
    add_test(NAME Python.Api COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                                     "${CMAKE_CURRENT_SOURCE_DIR}/tests")
    set_tests_properties(Python.Api PROPERTIES ENVIRONMENT
      "PYTHONPATH=${INCAL_PYTHON_DIR};INCAL_CLI=$<TARGET_FILE:incal>;INCAL_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
    # The docs check finds a wrong quoted number, key or flag (it runs the blocks with the module).
    add_test(NAME DocsCheck.FindsWhatItIsFor COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                                                     "${PROJECT_SOURCE_DIR}/tests/docs")
    set_tests_properties(DocsCheck.FindsWhatItIsFor PROPERTIES ENVIRONMENT
      "INCAL_SOURCE_DIR=${PROJECT_SOURCE_DIR};INCAL_BUILD_DIR=${PROJECT_BINARY_DIR}")
  else()
    message(STATUS "pytest, pandas or numpy missing for ${Python3_EXECUTABLE}: the Python API is not tested")
  endif()
endif()
