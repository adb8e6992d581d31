# The soak's 60-second CI version (label soak): rt-camera on the synthetic source, 1280x720,
# sacht-cubic, paced at 30 fps, for 60 s (bench/soak/rt_camera_soak.py; the 10-minute run and its
# numbers: bench/README.md). Asserts only what does not depend on the machine's speed: a clean
# exit 0 after SIGINT (no crash), frames processed > 0 and RSS growth <= 1 MB after a 20 s warm-up;
# latency is printed, not asserted. The TIMEOUT only guards a hang (60 s run + up to 60 s for the
# exit after SIGINT + setup on a slow machine).
add_test(NAME soak.rt_camera_60s
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/soak/rt_camera_soak.py
                 --rt-camera $<TARGET_FILE:rt-camera> --seconds 60 --warmup 20
                 --json ${CMAKE_CURRENT_BINARY_DIR}/soak_60s.json)
set_tests_properties(soak.rt_camera_60s PROPERTIES LABELS "soak;platform" TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "soak: PASS")
