cmake_minimum_required(VERSION 3.25)
project(liqcrit VERSION 0.1.0 LANGUAGES C CXX)

# Options. Everything is on by default; the sanitizer build is a separate build directory
# (see CMakePresets.json and scripts/test.sh).
option(LIQCRIT_BUILD_SIMULATOR "Build the reference simulator" ON)
option(LIQCRIT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LIQCRIT_BUILD_BENCH "Build the benchmarks" ON)
option(LIQCRIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LIQCRIT_WERROR "Treat warnings as errors" OFF)
option(LIQCRIT_FUZZ "Build the libFuzzer targets (tests/fuzz; clang)" OFF)
option(LIQCRIT_BUILD_PYTHON "Build the Python module (pybind11)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(cmake/Warnings.cmake)
# The Python extension links the static libraries: they must be position independent.
if(LIQCRIT_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(lib)
if(LIQCRIT_BUILD_SIMULATOR)
  add_subdirectory(simulator)
endif()
add_subdirectory(apps)
if(LIQCRIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(LIQCRIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIQCRIT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
