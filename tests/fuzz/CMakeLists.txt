# libFuzzer harnesses (INCAL_FUZZ=ON, with clang: scripts/fuzz.sh builds and
# runs them). Each links incal_core built with -fsanitize=fuzzer-no-link,
# address, undefined.
foreach(h csv config coefficients plugin_description number_text)
  add_executable(fuzz_${h} fuzz_${h}.cc)
  target_link_libraries(fuzz_${h} PRIVATE incal_core)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()
