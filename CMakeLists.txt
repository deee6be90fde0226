cmake_minimum_required(VERSION 3.25)
project(greenwave VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GREENWAVE_SANITIZE "Build with ASan/UBSan" OFF)
option(GREENWAVE_BUILD_TESTS "Build the test suite" ON)
option(GREENWAVE_BUILD_BENCH "Build the benchmarks" ON)
option(GREENWAVE_FUZZ "clang build of the libFuzzer targets only (tests/fuzz)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(GreenwaveTargets)

# The DP's slicing per 10 ms period (firmware/scheduler/task_table.hpp): units per slice and
# slices per period, sized so that a slice fits its budget on the core the image runs on. The
# host's: 20 × 5 (firmware/planner/README.md "Slices"); the cross build sets its own.
set(GREENWAVE_DP_UNITS_PER_SLICE 20 CACHE STRING "DP work units per dp_slice")
set(GREENWAVE_DP_SLICES_PER_PERIOD 5 CACHE STRING "dp_slice slices per 10 ms period")

if(CMAKE_CROSSCOMPILING)
  # The ECU image for a microcontroller (the `cortex-m7` preset): the firmware, the HAL
  # interfaces it runs on and the board's support, nothing of the host (docs/target.md).
  include(GreenwaveTargetImage)
  return()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# Debian's python3-can / python3-canmatrix live under the system interpreter; tests and the
# generator use it explicitly (a different python3 may come first on PATH).
set(GREENWAVE_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Interpreter with Debian's python3-* packages")

if(GREENWAVE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(GREENWAVE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

gw_generate_platform_config()

# SecOC's AES-128 CMAC: Debian's libmbedcrypto on the host (the target image builds its own
# from Debian's source package, cmake/GreenwaveTargetImage.cmake).
find_library(GW_MBEDCRYPTO mbedcrypto REQUIRED)

# Layers, bottom up. Each directory owns its CMakeLists.txt.
add_subdirectory(can_dbc)
add_subdirectory(firmware)
add_subdirectory(hal)
add_subdirectory(sim_host)
add_subdirectory(tools)
if(GREENWAVE_BUILD_TESTS)
  add_subdirectory(tests)
elseif(GREENWAVE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
