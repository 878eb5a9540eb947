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
find_package(PNG REQUIRED)
find_package(pugixml REQUIRED)  # Debian's CMake config (pugixml::pugixml) and archive

# Start-up of the formsim process (the report's kinematic run in 15 ms or less as a
# whole process). With libstdc++, yaml-cpp, libpng and zlib as shared objects, the dynamic loader
# resolves about 2 M instructions of symbols before main: `formsim --help` took 2.2 ms against
# 1.2 ms with them static (hyperfine -N -r 60, one invocation). With FORMSIM_STATIC_DEPS, a target
# whose FORMSIM_STATIC_DEPS property is true (the formsim program) links Debian's static archives
# of yaml-cpp, pugixml, libpng and zlib and links libstdc++ and libgcc statically; only glibc stays shared,
# and libmujoco, opened at its first call, brings its own shared libstdc++ (no C++ object crosses
# MuJoCo's C interface). Everything else (tests, the Python module: yaml-cpp's archive cannot go
# into a shared object) links the shared libraries. The sanitizer builds keep them all shared.
if(FORMSIM_SANITIZE OR FORMSIM_BUILD_FUZZ)
  set(FORMSIM_STATIC_DEPS_DEFAULT OFF)
else()
  set(FORMSIM_STATIC_DEPS_DEFAULT ON)
endif()
option(FORMSIM_STATIC_DEPS "Link the formsim program's libraries statically (all but glibc)"
       ${FORMSIM_STATIC_DEPS_DEFAULT})
set(formsim_static "$<BOOL:$<TARGET_PROPERTY:FORMSIM_STATIC_DEPS>>")
# formsim_yaml_cpp, formsim_png and formsim_pugixml are what the project links, each chosen by the
# linked target.
add_library(formsim_yaml_cpp INTERFACE)
add_library(formsim_png INTERFACE)
add_library(formsim_pugixml INTERFACE)
if(FORMSIM_STATIC_DEPS)  # else no target has the property, and the archives are not needed
  find_library(FORMSIM_YAML_CPP_ARCHIVE NAMES libyaml-cpp.a REQUIRED)
  find_library(FORMSIM_PUGIXML_ARCHIVE NAMES libpugixml.a REQUIRED)
  find_library(FORMSIM_PNG_ARCHIVE NAMES libpng16.a libpng.a REQUIRED)
  find_library(FORMSIM_ZLIB_ARCHIVE NAMES libz.a REQUIRED)
endif()
target_link_libraries(formsim_yaml_cpp INTERFACE
  "$<IF:${formsim_static},${FORMSIM_YAML_CPP_ARCHIVE},yaml-cpp>")
target_link_libraries(formsim_png INTERFACE
  "$<IF:${formsim_static},${FORMSIM_PNG_ARCHIVE},PNG::PNG>"
  "$<${formsim_static}:${FORMSIM_ZLIB_ARCHIVE}>" "$<${formsim_static}:m>")
target_include_directories(formsim_yaml_cpp INTERFACE
  "$<TARGET_PROPERTY:yaml-cpp,INTERFACE_INCLUDE_DIRECTORIES>")
target_include_directories(formsim_png INTERFACE ${PNG_INCLUDE_DIRS})
target_link_libraries(formsim_pugixml INTERFACE
  "$<IF:${formsim_static},${FORMSIM_PUGIXML_ARCHIVE},pugixml::pugixml>")
target_include_directories(formsim_pugixml INTERFACE
  "$<TARGET_PROPERTY:pugixml::pugixml,INTERFACE_INCLUDE_DIRECTORIES>")
# Link-time optimisation of the formsim program. The libraries the run's loop lives
# in (formsim_core, formsim_sim, formsim_io) are compiled with GCC's -flto and -ffat-lto-objects:
# the formsim program is linked with -flto, which inlines across them (the team's calls into the
# filters and supervisors, say), while tests, benchmarks and the Python module link their usual
# machine code. Same output bytes on the 15 comparison cases; the report's kinematic run: 3.6%
# fewer instructions (callgrind) and 5% less time (40 interleaved runs), README "Performance".
if(FORMSIM_SANITIZE OR FORMSIM_BUILD_FUZZ OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(FORMSIM_LTO_DEFAULT OFF)
else()
  set(FORMSIM_LTO_DEFAULT ON)
endif()
option(FORMSIM_LTO "Link the formsim program with link-time optimisation (GCC)" ${FORMSIM_LTO_DEFAULT})
if(FORMSIM_LTO)
  set(FORMSIM_LTO_OBJECTS -flto=auto -ffat-lto-objects)
endif()
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(mujoco 2.2 REQUIRED)
find_package(Threads REQUIRED)
find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)

# The Python API, on by default when pybind11 is found for Debian's python3 (never a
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

# Where the binary finds models/ and scripts/ at run time (overridable with FORMSIM_DATA_DIR):
# the source tree for a build tree's program and Python module; for installed ones, the data
# installed beside them (install rules below), found relative to the program (bin/) or to the
# Python package, so that `cmake --install build --prefix DIR` works for any DIR.
set(FORMSIM_SOURCE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
include(GNUInstallDirs)
set(FORMSIM_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/formsim")
# Debian's python3 reads /usr/lib/python3/dist-packages (prefix /usr) and
# /usr/local/lib/python3.X/dist-packages (prefix /usr/local, CMake's default).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_formsim_site "lib/python3/dist-packages")
else()
  set(_formsim_site "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages")
endif()
set(FORMSIM_PYTHON_INSTALL_DIR "${_formsim_site}" CACHE STRING
    "Where cmake --install puts the formsim Python package (relative to the prefix)")
if(IS_ABSOLUTE "${FORMSIM_PYTHON_INSTALL_DIR}")
  set(_formsim_python_full "${FORMSIM_PYTHON_INSTALL_DIR}/formsim")
else()
  set(_formsim_python_full "${CMAKE_INSTALL_PREFIX}/${FORMSIM_PYTHON_INSTALL_DIR}/formsim")
endif()
file(RELATIVE_PATH FORMSIM_DATA_FROM_BINDIR "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_FULL_DATADIR}/formsim")
file(RELATIVE_PATH FORMSIM_DATA_FROM_PYTHONDIR "${_formsim_python_full}"
     "${CMAKE_INSTALL_FULL_DATADIR}/formsim")

add_subdirectory(src)
if(FORMSIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# `cmake --install build [--prefix DIR]`: the program, its data and (python/) the Python package.
install(TARGETS formsim RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(DIRECTORY models scenarios studies DESTINATION "${FORMSIM_INSTALL_DATADIR}")
install(FILES scripts/plot_run.py scripts/plot_compare.py scripts/plot_study.py
              scripts/plot_delay_margin.py scripts/summarize_compare.py
        DESTINATION "${FORMSIM_INSTALL_DATADIR}/scripts")
install(DIRECTORY scripts/formsim_plots DESTINATION "${FORMSIM_INSTALL_DATADIR}/scripts"
        PATTERN "__pycache__" EXCLUDE)
install(PROGRAMS scripts/slurm/sweep.sbatch DESTINATION "${FORMSIM_INSTALL_DATADIR}/slurm")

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
