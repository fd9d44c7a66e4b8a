# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.25)
include(cmake/apflight_board_toolchain.cmake)  # before project(): cross boards pick their toolchain
project(apflight VERSION 0.1.0 LANGUAGES C CXX)

# apflight: flight software for quadrotor tail-sitters (see README.md).
# One build directory per board: build/<board>_<variant>, configured by the Makefile.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

set(APFLIGHT_BOARD "sitl/default" CACHE STRING "Board configuration under boards/ (e.g. sitl/default)")
option(APFLIGHT_WERROR "Treat warnings as errors" OFF)
option(APFLIGHT_BUILD_TESTS "Build unit and integration tests" ON)
# Cross builds skip the benchmarks: under an emulator they measure nothing.
if(CMAKE_CROSSCOMPILING)
  option(APFLIGHT_BUILD_BENCHMARKS "Build the Google Benchmark suite" OFF)
else()
  option(APFLIGHT_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(apflight_dependencies)
include(apflight_board)
include(apflight_msg)
include(apflight_helpers)
include(apflight_sanitize)

if(APFLIGHT_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

add_subdirectory(src/lib)
add_subdirectory(src/modules)
apflight_finalize_modules()
add_subdirectory(sitl)
add_subdirectory(src/apps)
if(APFLIGHT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
include(apflight_package)

