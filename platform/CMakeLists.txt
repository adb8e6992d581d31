# rt_platform: frame sources and sinks (V4L2, libcamera, files, synthetic) and rt-camera.
#
# rt_platform_core holds what the live pipeline needs without libcamera or image files (V4L2
# capture/output, synthetic source, Y4M, pixel formats, the threaded pipeline, the warp
# processors); the vm test links it into the executable it boots under qemu. rt_platform adds the
# libcamera source, still-image files and the PNG sink.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBCAMERA IMPORTED_TARGET libcamera)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
find_package(Threads REQUIRED)

qiwarp_add_library(rt_platform_core
  src/pixel_format.cpp
  src/frame_decoder.cpp
  src/frame_convert.cpp
  src/latency_stats.cpp
  src/latest_frame_queue.cpp
  src/pipeline.cpp
  src/synthetic_source.cpp
  src/y4m.cpp
  src/v4l2_device.cpp
  src/v4l2_capture.cpp
  src/v4l2_output.cpp
  src/warp_processor.cpp
  src/warp_settings.cpp
)
target_include_directories(rt_platform_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# libyuv (Debian's libyuv-dev has no pkg-config file): the vectorized YUV/RGB conversions.
find_path(LIBYUV_INCLUDE_DIR libyuv.h REQUIRED)
find_library(LIBYUV_LIBRARY yuv REQUIRED)
target_link_libraries(rt_platform_core PUBLIC rt_resample Threads::Threads PRIVATE PkgConfig::TURBOJPEG ${LIBYUV_LIBRARY})
target_include_directories(rt_platform_core PRIVATE ${LIBYUV_INCLUDE_DIR})
qiwarp_target_warnings(rt_platform_core)
target_compile_definitions(rt_platform_core PRIVATE
  QIWARP_PLATFORM_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The default calibration is compiled in (the .yml stays the source of truth).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/synthetic-1280x720.yml)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/synthetic-1280x720.yml QIWARP_BUNDLED_CALIB)
configure_file(src/bundled_calibration.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/bundled_calibration.h @ONLY)
target_include_directories(rt_platform_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The real-time engine (rt_resample/src/engine) when its Resampler is part of this build; until
# then the warp runs on rt_resample's reference path.
file(READ ${PROJECT_SOURCE_DIR}/rt_resample/src/engine/sources.cmake _qiwarp_engine_sources)
if(_qiwarp_engine_sources MATCHES "resampler\\.cpp")
  target_compile_definitions(rt_platform_core PUBLIC QIWARP_HAVE_ENGINE=1)
else()
  message(STATUS "rt_resample engine not in this build: rt-camera warps on the reference path")
endif()

qiwarp_add_library(rt_platform
  src/libcamera_cameras.cpp
  src/libcamera_source.cpp
  src/image_sources.cpp
  src/image_file.cpp          # still-image files (owned by the core issue, used by rt-warp)
)
target_link_libraries(rt_platform PRIVATE PkgConfig::LIBPNG PkgConfig::TURBOJPEG)  # image_file.cpp: PNG, JPEG
target_include_directories(rt_platform PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(rt_platform PUBLIC rt_platform_core rt_resample)
if(LIBCAMERA_FOUND)
  target_link_libraries(rt_platform PRIVATE PkgConfig::LIBCAMERA)
  target_compile_definitions(rt_platform PUBLIC QIWARP_HAVE_LIBCAMERA=1)
else()
  message(STATUS "libcamera not found: rt-camera is built without the libcamera source")
endif()
qiwarp_target_warnings(rt_platform)

qiwarp_install_headers(${CMAKE_CURRENT_SOURCE_DIR}/include)
if(QIWARP_INSTALL)
  # The bundled calibrations, for --calib and as examples (rt-camera's default is compiled in).
  install(DIRECTORY data/ DESTINATION ${QIWARP_INSTALL_DATADIR} FILES_MATCHING PATTERN "*.yml")
endif()


add_subdirectory(tools)
if(NOT QIWARP_BUILD_GSTREAMER STREQUAL "OFF")
  add_subdirectory(gstreamer)  # the GStreamer element qiwarp (AUTO: when GStreamer's dev files are found)
endif()
