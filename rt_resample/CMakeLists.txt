# rt_resample: the real-time core. Depends on Highway only (and on the generated kernel header).
# Sources are listed per area so that each area's owner edits only its own list:
#   src/reference/sources.cmake  double reference path, kernels, warps, camera models, calibration
#   src/engine/sources.cmake     Highway SIMD + fixed-point engine, static maps, pixel formats
add_library(rt_resample
  src/simd_targets.cpp
  src/convert.cpp
)
target_include_directories(rt_resample PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>   # generated/qi_kernels.h
)
target_link_libraries(rt_resample PUBLIC hwy::hwy)
qiwarp_target_warnings(rt_resample)
include(src/reference/sources.cmake)
include(src/engine/sources.cmake)

if(NOT QIWARP_PORTABLE_ONLY)
  add_subdirectory(tools)
endif()

# The Python module qiwarp (QIWARP_BUILD_PYTHON; a host build only: it links the host's Python).
if(NOT QIWARP_PORTABLE_ONLY AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(python)
endif()
