# The GStreamer plugin libgstqiwarp.so with the element `qiwarp` (docs/gstreamer.md).
#
# QIWARP_BUILD_GSTREAMER (top-level cache option): AUTO builds it when GStreamer's development
# files are found, ON requires them, OFF skips this folder (platform/CMakeLists.txt).
pkg_check_modules(QIWARP_GST IMPORTED_TARGET gstreamer-1.0>=1.18 gstreamer-base-1.0>=1.18 gstreamer-video-1.0>=1.18)
if(NOT QIWARP_GST_FOUND)
  if(QIWARP_BUILD_GSTREAMER STREQUAL "ON")
    message(FATAL_ERROR "QIWARP_BUILD_GSTREAMER=ON but gstreamer-1.0, gstreamer-base-1.0 or gstreamer-video-1.0 "
                        "was not found by pkg-config (Debian: libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev)")
  endif()
  message(STATUS "GStreamer development files not found: the qiwarp element is not built")
  return()
endif()

add_library(gstqiwarp MODULE gstqiwarp.cpp)
target_link_libraries(gstqiwarp PRIVATE rt_platform_core PkgConfig::QIWARP_GST)
target_compile_definitions(gstqiwarp PRIVATE QIWARP_VERSION="${PROJECT_VERSION}")
qiwarp_target_warnings(gstqiwarp)
# Alone in its folder, so GST_PLUGIN_PATH=<build>/gstreamer-1.0 loads exactly this plugin.
set(QIWARP_GST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/gstreamer-1.0 CACHE INTERNAL "the built qiwarp GStreamer plugin's folder")
set_target_properties(gstqiwarp PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${QIWARP_GST_PLUGIN_DIR})

if(QIWARP_INSTALL)
  # Where GStreamer looks for system plugins; the RPATH finds libqiwarp_*.so in <libdir>.
  install(TARGETS gstqiwarp LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/gstreamer-1.0)
  qiwarp_install_rpath(gstqiwarp ${CMAKE_INSTALL_LIBDIR}/gstreamer-1.0)
endif()
