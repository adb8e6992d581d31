cmake_minimum_required(VERSION 3.25)
project(qiwarp VERSION 0.1.0 LANGUAGES CXX)

# qiwarp: rt_resample (real-time quasi-interpolating resampler, Highway only) and the offline
# tools that share its origin (qi-design, meshfix-vol). See docs/ARCHITECTURE.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# QIWARP_PORTABLE_ONLY builds only what depends on Highway alone (rt_resample and its tests):
# that is what the aarch64 cross build compiles and runs under qemu.
option(QIWARP_PORTABLE_ONLY "Build only rt_resample and its tests (cross builds)" OFF)
option(QIWARP_BUILD_TESTS "Build the doctest suites" ON)
option(QIWARP_BUILD_BENCH "Build bench/ (rt-bench, rt-quality; OpenCV is optional)" ON)
set(QIWARP_AARCH64_TESTS AUTO CACHE STRING
    "Cross-build rt_resample for aarch64 and run its tests under qemu (ON, OFF, AUTO)")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(QiwarpWarnings)   # qiwarp_target_warnings(): -Wall -Wextra -Werror for project code

if(CMAKE_CROSSCOMPILING)
  include(QiwarpCrossHeaders)  # hwy::hwy and doctest::doctest without -isystem /usr/include
else()
  find_package(HWY 1.0 REQUIRED CONFIG)
endif()

if(QIWARP_BUILD_TESTS)
  enable_testing()
  include(QiwarpTesting)  # qiwarp_add_doctest(), doctest discovery
endif()

add_subdirectory(rt_resample)

if(NOT QIWARP_PORTABLE_ONLY)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  add_subdirectory(platform)
  add_subdirectory(offline_mesh)
  if(QIWARP_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
elseif(QIWARP_BUILD_BENCH)
  add_subdirectory(bench/speed)  # rt-bench needs rt_resample only (OpenCV, rt_platform optional)
endif()

if(QIWARP_BUILD_TESTS)
  add_subdirectory(tests)
  if(NOT QIWARP_PORTABLE_ONLY AND NOT CMAKE_CROSSCOMPILING)
    include(QiwarpAarch64)  # the cross build as an external project, its tests run under qemu
  endif()
endif()
