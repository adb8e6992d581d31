# rt_resample: the real-time core. Depends on Highway only (and on the generated kernel header).
# Sources are listed per area so that each area's owner edits only its own list:
#   src/reference/sources.cmake  double reference path, kernels, warps, camera models, calibration
#   src/engine/sources.cmake     Highway SIMD + fixed-point engine, static maps, pixel formats
qiwarp_add_library(rt_resample
  src/simd_targets.cpp
  src/convert.cpp
)
# "generated/qi_kernels.h" resolves against rt_resample/ in the tree and against
# include/qiwarp/ once installed (cmake/QiwarpInstall.cmake: QIWARP_INSTALL_GENERATED_INCLUDEDIR).
target_include_directories(rt_resample PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>   # generated/qi_kernels.h
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${QIWARP_INSTALL_GENERATED_INCLUDEDIR}>
)
target_link_libraries(rt_resample PUBLIC hwy::hwy)
qiwarp_target_warnings(rt_resample)
include(src/reference/sources.cmake)
include(src/engine/sources.cmake)
include(src/cli/sources.cmake)  # the tools' shared command-line grammar (rt_resample/cli.h)

qiwarp_install_headers(${CMAKE_CURRENT_SOURCE_DIR}/include)
if(QIWARP_INSTALL)
  install(FILES generated/qi_kernels.h DESTINATION ${QIWARP_INSTALL_GENERATED_INCLUDEDIR}/generated)
  # The JSON twin is data (the report-only fields, read by scripts), not a header.
  install(FILES generated/qi_kernels.json DESTINATION ${QIWARP_INSTALL_DATADIR})
endif()

if(QIWARP_BUILD_PLATFORM)
  add_subdirectory(tools)  # rt-warp reads and writes image files through rt_platform
endif()

# The Python module qiwarp (QIWARP_BUILD_PYTHON; a host build only: it links the host's Python).
if(NOT QIWARP_PORTABLE_ONLY AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(python)
endif()
