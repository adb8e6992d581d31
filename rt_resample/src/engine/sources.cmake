# Sources of the Highway SIMD / fixed-point engine (real-time engine issue).
target_sources(rt_resample PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/pixel_format.cpp
  ${CMAKE_CURRENT_LIST_DIR}/static_map.cpp
  ${CMAKE_CURRENT_LIST_DIR}/line_plan.cpp
  ${CMAKE_CURRENT_LIST_DIR}/prefilter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gather.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pack.cpp
  ${CMAKE_CURRENT_LIST_DIR}/worker_pool.cpp
  ${CMAKE_CURRENT_LIST_DIR}/resampler.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(rt_resample PUBLIC Threads::Threads)
