# Installs incal into a temporary prefix, builds examples/model-plugin
# against that installed SDK (find_package(incal)), and checks that the
# installed incal loads the plugin and fits a stand simulated with it.
set(work "${WORK_DIR}/sdk-example-check")
file(REMOVE_RECURSE "${work}")
set(prefix "${work}/prefix")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err WORKING_DIRECTORY "${work}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()
file(MAKE_DIRECTORY "${work}")
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/model-plugin" -B "${work}/build" -G "${GENERATOR}"
    "-DCMAKE_PREFIX_PATH=${prefix}")
run(${CMAKE_COMMAND} --build "${work}/build")
set(plugin_dir "${work}/build/lib/incal/plugins")
run("${prefix}/bin/incal" plugins --plugin-path "${plugin_dir}")
string(FIND "${last_output}" "example-scale-bias" found)
if(found EQUAL -1)
  message(FATAL_ERROR "installed incal does not list the example plugin:\n${last_output}")
endif()
file(WRITE "${work}/sim.yaml" "output: {dir: data}\nseed: 3\nreference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\nmodel: {plugin: example-scale-bias}\n")
file(WRITE "${work}/fit.yaml" "dataset: {path: data/stand.csv}\nreference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\nmodel: {plugin: example-scale-bias}\noutput: {dir: out}\n")
run("${prefix}/bin/incal" simulate sim.yaml --plugin-path "${plugin_dir}")
run("${prefix}/bin/incal" fit fit.yaml --quiet --plugin-path "${plugin_dir}")
file(READ "${work}/out/report.json" report)
string(FIND "${report}" "\"status\": \"converged\"" ok)
if(ok EQUAL -1)
  message(FATAL_ERROR "the fit with the example plugin did not converge:\n${report}")
endif()
# It enters a benchmark leaderboard with the installed incal bench (the SDK guide's recipe).
file(WRITE "${work}/suite.yaml" "tools: 3\nquick_tools: 2\ncontestants:\n"
     "  - {name: linear21, model: {plugin: linear21}, solver: {plugin: gauss-newton}}\n"
     "  - {name: example-scale-bias, model: {plugin: example-scale-bias}, solver: {plugin: gauss-newton}, scenarios: all}\n"
     "scenarios:\n  - name: scale-bias-stand\n    contestants: [linear21]\n"
     "    simulate: {seed: 5, reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}, model: {plugin: example-scale-bias}}\n")
run("${prefix}/bin/incal" bench suite.yaml --quick --quiet --out bench --plugin-path "${plugin_dir}")
file(READ "${work}/bench/bench.json" bench)
string(FIND "${bench}" "\"contestant\": \"example-scale-bias\"" entered)
if(entered EQUAL -1)
  message(FATAL_ERROR "the example plugin is not in the leaderboard:\n${bench}")
endif()
# The model conformance suite runs on the out-of-tree plugin too.
execute_process(COMMAND ${CMAKE_COMMAND} -E env "INCAL_TEST_PLUGIN_PATH=${plugin_dir}" "${TESTS_BIN}"
                        "--gtest_filter=AllModels/ModelConformance.*example_scale_bias*"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(FIND "${out}" "[  PASSED  ] 4 tests" passed)
if(NOT rc EQUAL 0 OR passed EQUAL -1)
  message(FATAL_ERROR "the conformance suite failed on the example plugin (${rc}):\n${out}${err}")
endif()
file(REMOVE_RECURSE "${work}")
message(STATUS "example plugin built against the installed SDK, loaded and fitted")
