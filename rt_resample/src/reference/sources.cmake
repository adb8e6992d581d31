# Sources of the double reference path (core issue): kernels, prefilter, reconstruction, warps,
# camera models, calibration files.
target_sources(rt_resample PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/border.cpp
  ${CMAKE_CURRENT_LIST_DIR}/kernels.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prefilter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/resample.cpp
)
