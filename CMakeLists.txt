cmake_minimum_required(VERSION 3.22)
project(seatbench VERSION 0.1.0 LANGUAGES C CXX)

# release build by default: the benchmark figures and the default matrix assume it
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SEATBENCH_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SEATBENCH_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(SEATBENCH_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
option(SEATBENCH_WERROR "Treat warnings on the project's own code as errors (CI builds)" OFF)
# Unity build: each target compiles its sources in batches of 16 as one translation unit, so
# Eigen, nlohmann_json, CLI11 and Catch2 are parsed and their templates instantiated once per
# batch instead of once per file (docs/performance.md "Build time"). A file-local name must then be unique
# within its target. Off for clang-tidy, which checks the files one by one.
option(SEATBENCH_UNITY "Unity (jumbo) build of every target" ON)
set(CMAKE_UNITY_BUILD ${SEATBENCH_UNITY})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)
set(SEATBENCH_SANITIZE "" CACHE STRING
    "Sanitizers for every target, e.g. address,undefined (empty: none)")

if(SEATBENCH_SANITIZE)
  # a sanitizer finding aborts the test that hit it instead of printing and going on
  add_compile_options(-fsanitize=${SEATBENCH_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SEATBENCH_SANITIZE})
endif()
if(SEATBENCH_BUILD_FUZZERS)
  # coverage instrumentation for the libraries; only the fuzz targets link libFuzzer's main
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The Python module (python/): built when pybind11 and the Python headers are there (Debian's
# pybind11-dev, python3-dev; ./dev.sh installs them). Debian's interpreter, which has python3-numpy,
# -pandas and -pytest, is preferred over another python3 on the PATH. Every library is then
# position-independent, to be linked into the module.
option(SEATBENCH_BUILD_PYTHON "Build the Python module when pybind11 is found" ON)
if(SEATBENCH_BUILD_PYTHON)
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    # a position-independent library may still inline its own functions
    add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU>:-fno-semantic-interposition>)
  else()
    message(STATUS "pybind11 not found (apt install pybind11-dev python3-dev): no Python module")
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(CLI11 2.0 REQUIRED)

# warnings on the project's own code only (imported libraries are SYSTEM includes)
add_library(seatbench_warnings INTERFACE)
# -Wconversion and -Wshadow for g++ (clang's -Wconversion also takes in -Wsign-conversion)
target_compile_options(seatbench_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<CXX_COMPILER_ID:GNU>:-Wconversion> $<$<CXX_COMPILER_ID:GNU>:-Wshadow>)
if(SEATBENCH_WERROR)
  target_compile_options(seatbench_warnings INTERFACE -Werror)
endif()

# The code no run spends its time in (the command line, the report, results files, regression
# and the tests) is compiled at -O1 in Release builds: about 20-30 % less compile time. The
# libraries a simulation runs in keep -O3. Results do not depend on it (no -ffast-math, no FMA
# contraction: the arithmetic is the same IEEE operations at any level).
add_library(seatbench_cold INTERFACE)
target_compile_options(seatbench_cold INTERFACE $<$<CONFIG:Release>:-O1>)

# no fused multiply-add anywhere, whatever -march a build adds: SimulateBatch's SIMD lanes and
# the scalar loop round alike (bench/engine/batch_kernel.hpp)
add_compile_options(-ffp-contract=off)

# every folder includes from the repository root
add_library(seatbench_root INTERFACE)
target_include_directories(seatbench_root INTERFACE ${PROJECT_SOURCE_DIR})

add_subdirectory(io)
add_subdirectory(plant)
add_subdirectory(damper)
add_subdirectory(controllers)
add_subdirectory(scenarios)
add_subdirectory(analysis)
# the example plug-in (include/seatbench_plugin.h), built as a user would build theirs
add_subdirectory(examples/plugin)
add_subdirectory(bench)
if(pybind11_FOUND)
  add_subdirectory(python)
endif()

# `cmake --install build [--prefix DIR]`: the command, the plug-in header a plug-in is compiled
# against, and the Python package
include(GNUInstallDirs)
install(TARGETS seatbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/seatbench_plugin.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(pybind11_FOUND)
  set(SEATBENCH_PYTHON_DIR ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
  install(TARGETS _seatbench LIBRARY DESTINATION ${SEATBENCH_PYTHON_DIR}/seatbench)
  install(FILES python/seatbench/__init__.py python/seatbench/__main__.py DESTINATION ${SEATBENCH_PYTHON_DIR}/seatbench)
endif()

if(SEATBENCH_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2.13 REQUIRED)
  include(Catch)
  add_subdirectory(tests)
endif()

# the libFuzzer targets, or (tests without fuzzers) the same targets over replay_main.cpp with
# a CTest corpus replay each
if(SEATBENCH_BUILD_FUZZERS OR SEATBENCH_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
