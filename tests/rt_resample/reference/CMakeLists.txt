# Suites of the double reference path, warps, camera maps, calibration, image files, rt-warp.
# rt_resample_reference_tests depends on rt_resample alone (also runs on aarch64 under qemu).
qiwarp_add_doctest(NAME rt_resample_reference_tests PORTABLE
  SOURCES reference_core_test.cpp warps_camera_test.cpp generated_kernels_test.cpp new_camera_matrix_test.cpp
  LIBS rt_resample
  LABELS rt_resample)
target_compile_definitions(rt_resample_reference_tests PRIVATE
  QIWARP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# Calibration files written by cv2.FileStorage and ROS camera_calibration, map files (numpy, PFM).
qiwarp_add_doctest(NAME rt_resample_calibration_formats_tests
  SOURCES calibration_formats_test.cpp
  LIBS rt_resample
  LABELS rt_resample)
target_compile_definitions(rt_resample_calibration_formats_tests PRIVATE
  QIWARP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

if(NOT TARGET rt_platform)  # image files and rt-warp need the platform
  return()
endif()

# Image files and the rt-warp command line (runs the built tool).
qiwarp_add_doctest(NAME rt_warp_cli_tests
  SOURCES image_file_cli_test.cpp
  LIBS rt_platform
  LABELS rt_resample)
target_compile_definitions(rt_warp_cli_tests PRIVATE
  RT_WARP_EXE="$<TARGET_FILE:rt-warp>"
  QIWARP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(rt_warp_cli_tests rt-warp)

# Hostile inputs (issue #17): deep calibration files, /dev/zero, header-only and oversized images,
# a PNG decompression bomb, truncated Y4M; rt-warp and rt-camera run under `ulimit -v` set by the
# test. zlib writes the PNG test files.
find_package(ZLIB REQUIRED)
qiwarp_add_doctest(NAME rt_hostile_inputs_tests
  SOURCES hostile_inputs_test.cpp
  LIBS rt_platform ZLIB::ZLIB
  LABELS "rt_resample;platform;cli")
target_compile_definitions(rt_hostile_inputs_tests PRIVATE
  RT_WARP_EXE="$<TARGET_FILE:rt-warp>"
  RT_CAMERA_EXE="$<TARGET_FILE:rt-camera>")
add_dependencies(rt_hostile_inputs_tests rt-warp rt-camera)
set_tests_properties(rt_hostile_inputs_tests PROPERTIES TIMEOUT 120)

# rt-warp --alpha / --balance / --remap .npy against cv2 (test-only reference; skipped without it).
add_test(NAME rt_warp_alpha_vs_cv2
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/rt_warp_alpha_vs_cv2.py $<TARGET_FILE:rt-warp>)
set_tests_properties(rt_warp_alpha_vs_cv2 PROPERTIES LABELS rt_resample SKIP_RETURN_CODE 77)

# The published PSNR numbers of the 30 x 12-degree rotation experiment (a few seconds).
qiwarp_add_doctest(NAME rt_resample_quality_tests
  SOURCES quality_published_test.cpp ${PROJECT_SOURCE_DIR}/bench/quality/quality_experiments.cpp
  LIBS rt_platform
  LABELS rt_resample)
target_include_directories(rt_resample_quality_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench/quality)

# Camera maps against OpenCV (test-only reference; OpenCV is linked into this executable only).
find_package(OpenCV QUIET COMPONENTS core calib3d imgproc)
if(OpenCV_FOUND)
  qiwarp_add_doctest(NAME rt_resample_opencv_maps_tests
    SOURCES opencv_camera_maps_test.cpp
    LIBS rt_resample ${OpenCV_LIBS}
    LABELS rt_resample)
  target_include_directories(rt_resample_opencv_maps_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
else()
  message(WARNING "OpenCV not found: the camera-map comparison with OpenCV is not built "
                  "(scripts/install-deps.sh installs libopencv-dev)")
endif()

# The bench's PSNR / SSIM against scikit-image's (python3-skimage, installed by install-deps.sh).
if(TARGET rt-quality)
  add_test(NAME rt_resample_metrics_vs_skimage
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/metrics_vs_skimage.sh $<TARGET_FILE:rt-warp> $<TARGET_FILE:rt-quality>)
  set_tests_properties(rt_resample_metrics_vs_skimage PROPERTIES LABELS rt_resample)
endif()
