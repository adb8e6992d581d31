# Sources of the double reference path (core issue): kernels, prefilter, reconstruction, warps,
# camera models, calibration files.
target_sources(rt_resample PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/border.cpp
  ${CMAKE_CURRENT_LIST_DIR}/kernels.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prefilter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/resample.cpp
)
target_sources(rt_resample PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/warps.cpp
  ${CMAKE_CURRENT_LIST_DIR}/camera_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/optimal_new_camera_matrix.cpp
  ${CMAKE_CURRENT_LIST_DIR}/config_tree.cpp
  ${CMAKE_CURRENT_LIST_DIR}/config_xml.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration.cpp
  ${CMAKE_CURRENT_LIST_DIR}/map_file.cpp
)
target_sources(rt_resample PRIVATE ${CMAKE_CURRENT_LIST_DIR}/quality.cpp)
