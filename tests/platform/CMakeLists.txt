# Platform suites (host): pixel formats, the threaded pipeline, sources and sinks, the warp
# processors, libcamera without a camera; rt-camera's command line. The real V4L2 driver test
# boots a kernel under qemu: tests/vm.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG_TEST REQUIRED IMPORTED_TARGET libturbojpeg)  # encodes MJPEG test frames
qiwarp_add_doctest(NAME platform_tests
  SOURCES libcamera_smoke_test.cpp formats_test.cpp sources_sinks_test.cpp warp_processor_test.cpp
          warp_settings_test.cpp live_path_test.cpp
  LIBS rt_platform PkgConfig::TURBOJPEG_TEST
  LABELS platform)
# Its own executable: it replaces the global operator new to count allocations.
qiwarp_add_doctest(NAME platform_pipeline_tests
  SOURCES pipeline_test.cpp
  LIBS rt_platform_core
  LABELS platform)
set_tests_properties(platform_tests platform_pipeline_tests PROPERTIES TIMEOUT 120)

# rt-camera end to end: exit codes and messages of the command line.
set(cam $<TARGET_FILE:rt-camera>)
function(rt_camera_test name regex)
  add_test(NAME rt_camera.${name} COMMAND ${ARGN})
  set_tests_properties(rt_camera.${name} PROPERTIES LABELS "platform;cli" TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "${regex}")
endfunction()
# Runs the bundled undistortion for 20 frames and checks the summary and the stats line form.
rt_camera_test(synthetic_frames "rt-camera: 20 frames in [0-9.]+ s: [0-9]+\\.[0-9] fps, latency p50 [0-9.]+ ms p99 [0-9.]+ ms, dropped 0"
  ${cam} --source synthetic --frames 20 --sink null)
# 20 undistorted 1280x720 frames: seconds each under ASan+UBSan on a busy 2-core machine (the
# timeout only guards a hang).
set_tests_properties(rt_camera.synthetic_frames PROPERTIES TIMEOUT 600)
rt_camera_test(no_such_device "cannot open /dev/video-qiwarp-none: No such file or directory"
  ${cam} --source v4l2:/dev/video-qiwarp-none)
rt_camera_test(calib_size_mismatch "calibration .* is for 1280x720 images but the stream is 640x480"
  ${cam} --source synthetic --size 640x480 --frames 1)
rt_camera_test(bad_option "unknown option '--bogus'" ${cam} --bogus)
rt_camera_test(bad_kernel "--kernel: unknown kernel 'no-such-kernel'" ${cam} --kernel no-such-kernel)
# The processing options come from platform::warp_setting_table() (shared with the GStreamer element).
rt_camera_test(help_lists_warp_settings
  "--calib FILE.*--warp W.*--kernel NAME.*--border B.*--fill V.*--model M.*--alpha A.*--threads N.*--arithmetic A"
  ${cam} --help)
rt_camera_test(bad_threads "--threads: wants an integer in 1..256, got '2.7'" ${cam} --threads 2.7)
rt_camera_test(alpha_rotate "--alpha: applies to the undistort warp only" ${cam} --warp rotate:3 --alpha 0.5)
rt_camera_test(alpha_fixed_point "undistort \\(synthetic-1280x720.yml \\(bundled\\), pinhole 5 coefficients, alpha 0.5\\).*fixed.*rt-camera: 3 frames"
  ${cam} --source synthetic --alpha 0.5 --arithmetic fixed --kernel sacht-linear --frames 3)
rt_camera_test(libcamera_no_camera "libcamera: no camera found" ${cam} --source libcamera)
rt_camera_test(list_devices "libcamera" ${cam} --list-devices)
add_test(NAME rt_camera.exit_codes COMMAND sh -c
  "${cam} --bogus 2>/dev/null; a=$?; ${cam} --source v4l2:/dev/video-qiwarp-none 2>/dev/null; b=$?; \
   ${cam} --source synthetic --size 640x480 --frames 1 2>/dev/null; c=$?; echo \"codes $a $b $c\"")
set_tests_properties(rt_camera.exit_codes PROPERTIES LABELS "platform;cli" PASS_REGULAR_EXPRESSION "codes 2 1 2")

# The real-driver test under qemu lives in tests/vm (its own folder: initramfs, kernel, guest code).
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../vm ${CMAKE_CURRENT_BINARY_DIR}/../vm)
# SIGINT mid-run: a clean stop (exit 0, the summary printed) within the test's timeout. The signal
# is sent once a stats line shows the pipeline running (not after a sleep that a slow machine may
# spend in setup).
set(sigint_log ${CMAKE_CURRENT_BINARY_DIR}/sigint.log)
add_test(NAME rt_camera.sigint COMMAND sh -c
  "${cam} --source synthetic --size 640x360 --warp rotate:3 --fps 30 --sink null 2>${sigint_log} & pid=$!; \
   until grep -q 'fps, latency' ${sigint_log} || ! kill -0 $pid 2>/dev/null; do sleep 0.1; done; \
   kill -INT $pid; wait $pid; s=$?; cat ${sigint_log}; echo \"exit $s\"")
set_tests_properties(rt_camera.sigint PROPERTIES LABELS "platform;cli" TIMEOUT 30
  PASS_REGULAR_EXPRESSION "SIGINT, stopping.*rt-camera: [0-9]+ frames in .*exit 0")
# SIGINT / SIGTERM during setup: the process ends at once, by the signal (exit 130 / 143 from the
# shell), instead of after the setup (#17). Setup is held in the open() of a FIFO sink, so the
# signal lands in it on any machine (see the script).
add_test(NAME rt_camera.signal_during_setup COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/signal_during_setup.sh
  ${cam} ${CMAKE_CURRENT_BINARY_DIR}/signal_during_setup)
set_tests_properties(rt_camera.signal_during_setup PROPERTIES LABELS "platform;cli" TIMEOUT 60
  PASS_REGULAR_EXPRESSION "SIGINT during setup, exiting.*exit 130.*SIGTERM during setup, exiting.*exit 143")
# Y4M to a pipe whose reader leaves early: EPIPE ends the run cleanly.
add_test(NAME rt_camera.y4m_pipe COMMAND sh -c
  "{ ${cam} --source synthetic --size 320x240 --warp rotate:3 --sink y4m:- --quiet; echo \"rt-camera exit $?\" >&2; } | head -c 100000 | wc -c")
set_tests_properties(rt_camera.y4m_pipe PROPERTIES LABELS "platform;cli" TIMEOUT 30
  PASS_REGULAR_EXPRESSION "rt-camera exit 0")
# A Y4M file written by one run is the source of the next; PNG frames land where asked.
set(cli_dir ${CMAKE_CURRENT_BINARY_DIR}/cli)
add_test(NAME rt_camera.y4m_file_round_trip COMMAND sh -c
  "rm -rf ${cli_dir} && mkdir -p ${cli_dir} && \
   ${cam} --source synthetic --size 320x240 --warp rotate:2 --frames 6 --sink y4m:${cli_dir}/a.y4m --quiet && \
   ${cam} --source file:${cli_dir}/a.y4m --warp rotate:-2 --sink png:${cli_dir} --quiet && ls ${cli_dir}")
set_tests_properties(rt_camera.y4m_file_round_trip PROPERTIES LABELS "platform;cli" TIMEOUT 60
  PASS_REGULAR_EXPRESSION "rt-camera: 6 frames in .*frame_00005.png")
