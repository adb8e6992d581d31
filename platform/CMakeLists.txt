# rt_platform: frame sources and sinks (V4L2, libcamera, files, synthetic) and rt-camera.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBCAMERA IMPORTED_TARGET libcamera)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)

add_library(rt_platform
  src/libcamera_cameras.cpp
  src/image_file.cpp          # still-image files (owned by the core issue, used by rt-warp)
)
target_link_libraries(rt_platform PRIVATE PkgConfig::LIBPNG)
target_include_directories(rt_platform PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rt_platform PUBLIC rt_resample)
if(LIBCAMERA_FOUND)
  target_link_libraries(rt_platform PRIVATE PkgConfig::LIBCAMERA)
  target_compile_definitions(rt_platform PUBLIC QIWARP_HAVE_LIBCAMERA=1)
else()
  message(STATUS "libcamera not found: rt-camera is built without the libcamera source")
endif()
qiwarp_target_warnings(rt_platform)

add_subdirectory(tools)
