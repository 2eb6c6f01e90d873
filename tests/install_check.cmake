# Installs the build into a temporary prefix and checks that the installed
# incal finds its own plugins (from <prefix>/lib/incal/plugins) with no
# environment set, and that the SDK headers are installed.
set(prefix "${WORK_DIR}/install-check-prefix")
file(REMOVE_RECURSE "${prefix}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
foreach(f bin/incal include/incal/plugin_abi.h include/incal/model_sdk.h include/incal/sdk_options.h include/incal/solver_sdk.h
          lib/incal/plugins/incal_model_linear21.so lib/incal/plugins/incal_solver_gauss-newton.so)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=INCAL_PLUGIN_PATH "${prefix}/bin/incal" plugins --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "installed incal plugins failed (${rc}): ${out}${err}")
endif()
string(FIND "${out}" "\"file\": \"${prefix}/lib/incal/plugins/incal_model_linear21.so\"" found)
if(found EQUAL -1)
  message(FATAL_ERROR "installed incal did not load linear21 from its own prefix:\n${out}")
endif()
# Beside the build tree it came from, the installed incal searches only its
# own prefix: no "is in both" warnings, and the build tree is not on its path.
string(FIND "${out}" "${BUILD_DIR}/lib" build_dir_found)
if(NOT build_dir_found EQUAL -1)
  message(FATAL_ERROR "installed incal searches the build tree:\n${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=INCAL_PLUGIN_PATH "${prefix}/bin/incal" fit
                        "${SOURCE_DIR}/configs/fit.yaml" --quiet --out "${prefix}/fit-out"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err STREQUAL "")
  message(FATAL_ERROR "installed incal fit printed to stderr or failed (${rc}):\n${err}")
endif()
# The installed Python package (when it was built) finds the installed plugins too.
file(GLOB python_module "${prefix}/lib/python3/dist-packages/incal/_incal*.so")
if(python_module AND EXISTS /usr/bin/python3)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=INCAL_PLUGIN_PATH
                          "PYTHONPATH=${prefix}/lib/python3/dist-packages" /usr/bin/python3 -c
                          "import incal; print([p['file'] for p in incal.plugins() if p['name'] == 'linear21'][0])"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(FIND "${out}" "${prefix}/lib/incal/plugins/incal_model_linear21.so" found)
  if(NOT rc EQUAL 0 OR found EQUAL -1)
    message(FATAL_ERROR "the installed Python package did not load linear21 from its prefix (${rc}):\n${out}${err}")
  endif()
endif()
file(REMOVE_RECURSE "${prefix}")
message(STATUS "installed incal finds its plugins in ${prefix}/lib/incal/plugins")
