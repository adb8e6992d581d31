# The GStreamer element qiwarp (platform/gstreamer): in-process pipelines against the engine, and
# gst-inspect-1.0 on the built plugin. Both load the plugin from the build tree
# (GST_PLUGIN_PATH) with a registry of their own in this folder, never the user's.
find_package(PkgConfig REQUIRED)
pkg_check_modules(QIWARP_GST_TEST REQUIRED IMPORTED_TARGET
                  gstreamer-1.0 gstreamer-base-1.0 gstreamer-video-1.0 gstreamer-app-1.0)

qiwarp_add_doctest(NAME gstreamer_tests
  SOURCES gstqiwarp_test.cpp
  LIBS rt_platform_core PkgConfig::QIWARP_GST_TEST
  LABELS gstreamer)
add_dependencies(gstreamer_tests gstqiwarp)
target_compile_definitions(gstreamer_tests PRIVATE
  QIWARP_GST_PLUGIN_DIR="${QIWARP_GST_PLUGIN_DIR}"
  QIWARP_GST_TEST_REGISTRY="${CMAKE_CURRENT_BINARY_DIR}/registry-tests.bin"
  QIWARP_GST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  QIWARP_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
  QIWARP_GST_DOCS="${PROJECT_SOURCE_DIR}/docs/gstreamer.md")
set_tests_properties(gstreamer_tests PROPERTIES TIMEOUT 300)

# gst-inspect-1.0 finds the element in the built plugin and lists every property of the warp
# settings table (platform/src/warp_settings.cpp), which it prints sorted by name.
find_program(QIWARP_GST_INSPECT gst-inspect-1.0)
if(QIWARP_GST_INSPECT)
  add_test(NAME gstreamer.inspect COMMAND ${QIWARP_GST_INSPECT} qiwarp)
  set_tests_properties(gstreamer.inspect PROPERTIES LABELS gstreamer TIMEOUT 60
    ENVIRONMENT "GST_PLUGIN_PATH=${QIWARP_GST_PLUGIN_DIR};GST_REGISTRY=${CMAKE_CURRENT_BINARY_DIR}/registry-inspect.bin"
    PASS_REGULAR_EXPRESSION
      "Klass +Filter/Effect/Video.*Filename +${QIWARP_GST_PLUGIN_DIR}/libgstqiwarp\\.so.*GRAY16_LE.*NV12.*alpha +:.*arithmetic +:.*border +:.*calib +:.*fill +:.*kernel +:.*Default: \"sacht-quadratic\".*model +:.*threads +:.*Integer\\. Range: 1 - 256 Default: 1 .*warp +:.*Default: \"undistort\""
    FAIL_REGULAR_EXPRESSION "CRITICAL|No such element")
else()
  message(STATUS "gst-inspect-1.0 not found: the gstreamer.inspect test is not registered")
endif()
