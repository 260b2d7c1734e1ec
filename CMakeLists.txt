cmake_minimum_required(VERSION 3.16)
project(Sinew VERSION 0.1.0 LANGUAGES CXX)

# Simbody 3.7's headers do not compile as C++20 (SIMBODY-NOTES.md).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SINEW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SINEW_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SINEW_USE_CCACHE "Compile through ccache when it is installed" ON)
option(SINEW_USE_PCH "Precompile Simbody.h for the engine" ON)
option(SINEW_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang; instruments everything)" OFF)

if(SINEW_USE_CCACHE)
  find_program(SINEW_CCACHE ccache)
  if(SINEW_CCACHE)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${SINEW_CCACHE})
  endif()
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(SINEW_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/sinew/plugins)
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

find_package(Simbody 3.7 CONFIG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(thread_pool CONFIG REQUIRED)  # Debian libthread-pool-dev: the sweeps' worker pool
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Calls between functions of one shared library (libsinew_engine, a plugin)
# may bind locally and be inlined: nothing interposes Sinew's own symbols, and
# without it each call to an exported function (Model::muscleModel,
# SimmSpline::piece, ...) goes through the PLT and cannot be inlined.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()

if(SINEW_BUILD_FUZZERS)
  # Every library is instrumented for coverage and checked by ASan and UBSan
  # (UB aborts, so libFuzzer keeps the input); only the fuzz executables link
  # libFuzzer itself (fuzz/CMakeLists.txt). Simbody stays uninstrumented.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SINEW_BUILD_FUZZERS needs clang (CXX=clang++), got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fsanitize=fuzzer-no-link -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(engine)
add_subdirectory(plugins)
add_subdirectory(tools/server)
add_subdirectory(tools/sinew)
if(SINEW_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(SINEW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SINEW_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG)
  if(benchmark_FOUND)
    add_subdirectory(tools/benchmarks)
  else()
    message(STATUS "Google Benchmark not found: benchmarks are not built")
  endif()
endif()
