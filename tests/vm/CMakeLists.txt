# The real-driver test (ctest label vm): boots Debian's kernel under qemu-system-x86_64 with an
# initramfs holding vivid's modules, busybox and vivid_vm_test, which streams vivid's capture
# device through the real pipeline and exercises the driver's failure paths (vivid's fault
# injection: disconnect, dropped buffers, error-flagged buffers, a fatal streaming error; a slow
# consumer), in-process and through rt-camera. The kernel comes
# from `apt-get download linux-image-amd64` into the build tree (scripts/vm/fetch-kernel.sh).
#
# vivid_vm_test links rt_platform_core only (V4L2 + pipeline + warp, no libcamera / libpng). Debian
# ships Highway only as a shared library, so the executable is dynamic: its libraries (libc,
# libstdc++, libhwy, libturbojpeg) are copied into the initramfs next to it.
add_executable(vivid_vm_test vivid_vm_test.cpp)
target_link_libraries(vivid_vm_test PRIVATE qiwarp_test_main rt_platform_core)
qiwarp_target_warnings(vivid_vm_test)

# rt-camera goes into the image too: the fault cases run it against the driver as a user would.
add_dependencies(vivid_vm_test rt-camera)
add_test(NAME platform_vm_vivid
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/vm/run-vivid-test.sh ${PROJECT_BINARY_DIR}/vm
          $<TARGET_FILE:vivid_vm_test> --duration=true -- ${PROJECT_SOURCE_DIR}/platform/data/vivid-640x480.yml
          $<TARGET_FILE:rt-camera>)
# qemu itself is bounded by QIWARP_VM_TIMEOUT (480 s, scripts/vm/boot.sh); this is the backstop.
# RUN_SERIAL: vivid paces frames by wall time, so a starved emulator would skip sequence numbers.
set_tests_properties(platform_vm_vivid PROPERTIES LABELS "vm;platform" TIMEOUT 600 RUN_SERIAL TRUE)
