cmake_minimum_required(VERSION 3.25)
project(qiwarp VERSION 0.1.0 LANGUAGES CXX)

# qiwarp: rt_resample (real-time quasi-interpolating resampler, Highway only) and the offline
# tools that share its origin (qi-design, meshfix-vol). See docs/ARCHITECTURE.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
endif()
# Every path below is relative to this project (PROJECT_* / CMAKE_CURRENT_*), never CMAKE_SOURCE_DIR,
# so a parent project can add_subdirectory() this tree (docs/install.md).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# QIWARP_PORTABLE_ONLY builds only what depends on Highway alone (rt_resample and its tests):
# that is what the aarch64 cross build compiles and runs under qemu.
option(QIWARP_PORTABLE_ONLY "Build only rt_resample and its tests (cross builds)" OFF)
# Parts a parent project (add_subdirectory) may leave out. rt_resample is always built.
option(QIWARP_BUILD_PLATFORM "Build platform/ (rt_platform, rt-camera) and rt-warp" ON)
option(QIWARP_BUILD_MESH "Build offline_mesh/ (qi-design, meshfix-vol) and their tests" ON)
option(QIWARP_BUILD_TESTS "Build the doctest suites" ${PROJECT_IS_TOP_LEVEL})
option(QIWARP_BUILD_BENCH "Build bench/ (rt-bench, rt-quality; OpenCV is optional)" ${PROJECT_IS_TOP_LEVEL})
set(QIWARP_AARCH64_TESTS AUTO CACHE STRING
    "Cross-build rt_resample for aarch64 and run its tests under qemu (ON, OFF, AUTO; needs QIWARP_BUILD_TESTS)")
set_property(CACHE QIWARP_AARCH64_TESTS PROPERTY STRINGS AUTO ON OFF)
# Shared libraries (SONAME libqiwarp_<name>.so.0) when qiwarp is installed on its own; a parent
# project gets static libraries it links in. Portable-only (cross / embedded) builds are static.
if(PROJECT_IS_TOP_LEVEL AND NOT QIWARP_PORTABLE_ONLY)
  set(_qiwarp_shared_default ON)
else()
  set(_qiwarp_shared_default OFF)
endif()
option(QIWARP_BUILD_SHARED "Build qiwarp's libraries as shared libraries" ${_qiwarp_shared_default})
option(QIWARP_INSTALL "Generate qiwarp's install rules and CMake package" ${PROJECT_IS_TOP_LEVEL})
if(QIWARP_PORTABLE_ONLY)
  set(QIWARP_BUILD_PLATFORM OFF)
  set(QIWARP_BUILD_MESH OFF)
endif()

# Bindings into users' pipelines, each added by its own folder (platform/gstreamer/,
# rt_resample/python/) with its own install() rules. AUTO builds it when its Debian packages are
# found (GStreamer 1.22 dev / pybind11 + python3-dev), ON makes their absence an error, OFF skips it.
# Their install() rules: under if(QIWARP_INSTALL), with qiwarp_install_rpath() (cmake/QiwarpInstall.cmake).
set(QIWARP_BUILD_GSTREAMER AUTO CACHE STRING
    "Build the GStreamer element in platform/gstreamer (AUTO, ON, OFF)")
set_property(CACHE QIWARP_BUILD_GSTREAMER PROPERTY STRINGS AUTO ON OFF)
set(QIWARP_BUILD_PYTHON AUTO CACHE STRING
    "Build the Python module in rt_resample/python (AUTO, ON, OFF)")
set_property(CACHE QIWARP_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(QiwarpWarnings)   # qiwarp_target_warnings(): -Wall -Wextra -Werror for project code
include(QiwarpInstall)    # qiwarp_add_library(), GNUInstallDirs, qiwarp_install_rpath(), the package
# Every library may end up in a shared object (the GStreamer plugin, the Python module).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

if(CMAKE_CROSSCOMPILING)
  include(QiwarpCrossHeaders)  # hwy::hwy and doctest::doctest without -isystem /usr/include
elseif(NOT TARGET hwy::hwy)
  find_package(HWY 1.0 REQUIRED CONFIG)
endif()

if(QIWARP_BUILD_TESTS)
  enable_testing()
  include(QiwarpTesting)  # qiwarp_add_doctest(), doctest discovery
endif()

add_subdirectory(rt_resample)

if(QIWARP_BUILD_PLATFORM)
  add_subdirectory(platform)
endif()
if(QIWARP_BUILD_MESH)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  add_subdirectory(offline_mesh)
endif()
if(QIWARP_BUILD_BENCH)
  add_subdirectory(bench)  # rt-bench needs rt_resample only (OpenCV, rt_platform optional)
endif()

if(QIWARP_BUILD_TESTS)
  add_subdirectory(tests)
  if(NOT QIWARP_PORTABLE_ONLY AND NOT CMAKE_CROSSCOMPILING)
    include(QiwarpAarch64)  # the cross build as an external project, its tests run under qemu
  endif()
endif()

if(QIWARP_INSTALL)
  install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
  install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
  qiwarp_install_package()  # last: every library has joined the export set
endif()
