cmake_minimum_required(VERSION 3.25)
project(incal VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(INCAL_NATIVE "Compile with -march=native (fast, not portable)" OFF)
option(INCAL_BUILD_TESTS "Build the test suite" ON)
option(INCAL_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(INCAL_FUZZ "Build the libFuzzer harnesses (clang; scripts/fuzz.sh)" OFF)
set(INCAL_SANITIZE "" CACHE STRING "Sanitizers for the whole build, e.g. address,undefined or thread (scripts/sanitizers.sh)")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()
if(INCAL_NATIVE)
  add_compile_options(-march=native)
endif()
add_compile_options(-Wall -Wextra)
if(INCAL_SANITIZE)
  add_compile_options(-fsanitize=${INCAL_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${INCAL_SANITIZE})
endif()
if(INCAL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
# Ceres' headers only (ceres/jet.h for exact Jacobians in model plugins); no
# incal target links the Ceres library in this tree.
find_path(INCAL_CERES_INCLUDE_DIR ceres/jet.h REQUIRED)

# The build tree mirrors the install tree: bin/ and lib/incal/plugins/.
set(INCAL_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/incal/plugins")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
set(INCAL_PLUGIN_OUTPUT_DIR "${PROJECT_BINARY_DIR}/lib/incal/plugins")
set(INCAL_SDK_INCLUDE_DIR "${PROJECT_SOURCE_DIR}/core/sdk")  # the plugin SDK alone: plugins see nothing else
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(IncalPlugin)

# The plugin SDK as a CMake package: find_package(incal) for plugins built
# outside this tree (examples/model-plugin/).
include(CMakePackageConfigHelpers)
file(STRINGS "${PROJECT_SOURCE_DIR}/core/sdk/incal/plugin_abi.h" _abi REGEX "define INCAL_PLUGIN_ABI_VERSION")
string(REGEX MATCH "[0-9]+" INCAL_PLUGIN_ABI_VERSION "${_abi}")
configure_package_config_file(cmake/incalConfig.cmake.in "${PROJECT_BINARY_DIR}/incalConfig.cmake"
  INSTALL_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/incal" PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/incalConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/incalConfig.cmake" "${PROJECT_BINARY_DIR}/incalConfigVersion.cmake"
              cmake/IncalPlugin.cmake DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/incal")

add_subdirectory(core)
if(NOT INCAL_FUZZ)  # a fuzzing build needs the core library only
  add_subdirectory(plugins)
  add_subdirectory(cli)
endif()

if(NOT INCAL_FUZZ)
  add_subdirectory(examples/library)
endif()
if(INCAL_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(INCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NOT INCAL_FUZZ)
  add_subdirectory(python)
endif()
if(INCAL_BUILD_BENCHMARKS AND NOT INCAL_FUZZ)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(benchmarks)
  else()
    message(STATUS "Google Benchmark not found: benchmarks are not built")
  endif()
endif()
