# The quality bench (core issue): the thesis's experiments on natural images, double reference path.
add_library(qiwarp_quality STATIC quality_experiments.cpp)
target_include_directories(qiwarp_quality PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qiwarp_quality PUBLIC rt_resample)
qiwarp_target_warnings(qiwarp_quality)

add_executable(rt-quality rt_quality_main.cpp)
target_link_libraries(rt-quality PRIVATE qiwarp_quality rt_platform)
qiwarp_target_warnings(rt-quality)
qiwarp_install_programs(rt-quality)

if(QIWARP_BUILD_TESTS)
  # The output folder is made with std::filesystem, not a shell: a quote and a ';' in its name are
  # just characters (no 'pwned' file appears, the results land in the folder as named).
  set(_odd_dir "${CMAKE_CURRENT_BINARY_DIR}/odd dir/it's; touch pwned")
  add_test(NAME rt_quality_out_dir_is_not_a_shell_word COMMAND sh -c
    "rm -rf \"$1/odd dir\" && cd \"$1\" && \"$2\" --fast --kernels sacht-linear --images \"$3\" --out \"$4\" && test -f \"$4/quality.md\" && test ! -e pwned && echo out-dir-ok"
    sh ${CMAKE_CURRENT_BINARY_DIR} $<TARGET_FILE:rt-quality>
    /usr/lib/python3/dist-packages/skimage/data/chessboard_GRAY.png "${_odd_dir}")
  set_tests_properties(rt_quality_out_dir_is_not_a_shell_word PROPERTIES LABELS cli TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "out-dir-ok")
endif()
