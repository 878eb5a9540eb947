cmake_minimum_required(VERSION 3.22)
project(formsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FORMSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FORMSIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(FORMSIM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(FORMSIM_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(FORMSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FORMSIM_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FORMSIM_BUILD_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  # ASan and UBSan everywhere; libFuzzer's coverage instrumentation only where the scenario
  # loader's inputs go (FORMSIM_FUZZ_COVERAGE, on formsim_io and formsim_sim), so that the same
  # tree also runs the sanitizer tests of the core at ASan's speed (scripts/ci-extra.sh). The
  # fuzz targets link the fuzzer itself.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  set(FORMSIM_FUZZ_COVERAGE -fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(mujoco 2.2 REQUIRED)
find_package(Threads REQUIRED)
find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)

# The Python API (issue 16), on by default when pybind11 is found for Debian's python3 (never a
# python3 earlier on PATH: that may be another interpreter, without numpy).
set(FORMSIM_PYTHON_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH "The Python the formsim module is built for")
set(Python3_EXECUTABLE "${FORMSIM_PYTHON_EXECUTABLE}")
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
option(FORMSIM_BUILD_PYTHON "Build the formsim Python module (python/)" ${pybind11_FOUND})
if(FORMSIM_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "FORMSIM_BUILD_PYTHON needs pybind11 for ${FORMSIM_PYTHON_EXECUTABLE} (python3-pybind11)")
  endif()
  # The extension is a shared object that links the project's static libraries.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Build time (CI has 25 minutes on 2 cores): Eigen's dense headers take about 2 s to parse, and
# nlohmann/json and yaml-cpp 2.6 and 1.4 s, in every file that includes them; each library
# parses them once, into a precompiled header of its own (a shared one would need the same flags
# in every library, which the fuzz build's coverage options break). FORMSIM_PCH=OFF turns it off.
option(FORMSIM_PCH "Precompile the heavy third-party headers per target" ON)
# The headers: FORMSIM_PCH_CORE for the pure libraries, FORMSIM_PCH_IO for those that read and
# write files (io, app, render).
set(FORMSIM_PCH_CORE <Eigen/Dense> <optional> <string> <vector>)
set(FORMSIM_PCH_IO ${FORMSIM_PCH_CORE} <nlohmann/json.hpp> <yaml-cpp/yaml.h>)
function(formsim_precompile target)
  if(FORMSIM_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# Where the binary finds models/ and scripts/ at run time (overridable with FORMSIM_DATA_DIR).
set(FORMSIM_SOURCE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(src)
if(FORMSIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(FORMSIM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

if(FORMSIM_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(FORMSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
