# The command-line grammar every tool shares (rt_resample/cli.h): the module's suite, then one
# CTest test per rule per tool. Every usage error must exit 2 before any file is opened (the
# arguments name files that do not exist: opening one first would give another message), so the
# tests are cheap and run nothing.
qiwarp_add_doctest(NAME cli_tests PORTABLE
  SOURCES cli_test.cpp
  LIBS rt_resample
  LABELS cli)
# The atomic-output facility (rt_resample/atomic_output.h): host only (it forks and signals).
qiwarp_add_doctest(NAME atomic_output_tests
  SOURCES atomic_output_test.cpp
  LIBS rt_resample
  LABELS cli)
if(TARGET rt_platform)
  qiwarp_add_doctest(NAME cli_platform_tests
    SOURCES cli_platform_test.cpp
    LIBS rt_platform
    LABELS cli)
  if(TARGET rt-warp)  # rt-warp's border default, run on a small file
    target_compile_definitions(cli_platform_tests PRIVATE RT_WARP_EXE="$<TARGET_FILE:rt-warp>")
    add_dependencies(cli_platform_tests rt-warp)
  endif()
endif()

# qiwarp_cli_rule(TOOL RULE REGEX ARGS...): runs TOOL ARGS, then prints "exit <status>"; the
# combined output must match REGEX (so REGEX checks the message and the exit status).
function(qiwarp_cli_rule tool rule regex)
  if(NOT TARGET ${tool})
    return()
  endif()
  add_test(NAME cli.${tool}.${rule}
           COMMAND sh -c "\"$0\" \"$@\"; echo \"exit $?\"" $<TARGET_FILE:${tool}> ${ARGN})
  set_tests_properties(cli.${tool}.${rule} PROPERTIES LABELS cli TIMEOUT 30 PASS_REGULAR_EXPRESSION "${regex}")
endfunction()

set(_none /nonexistent-qiwarp-cli)
set(_version "[0-9]+\\.[0-9]+\\.[0-9]+ \\(Highway targets: [A-Z0-9_ ]+\\)[\r\n]+exit 0")
set(_exit2 "\\(see --help\\)[\r\n]+exit 2")

# Every installed tool: --version, --help, and an unknown option is a usage error.
foreach(tool rt-warp rt-camera rt-bench rt-quality qi-design meshfix-vol meshfix-check meshfix-vol-apps)
  qiwarp_cli_rule(${tool} version "${tool} ${_version}" --version)
  qiwarp_cli_rule(${tool} unknown_option "unknown option '--no-such-option'.*exit 2" --no-such-option)
  qiwarp_cli_rule(${tool} help "usage: .*-h, --help .*--version .*exit 0" --help)
endforeach()

# rt-bench: --opt=value is parsed (the later error is about --maps), integers strictly.
qiwarp_cli_rule(rt-bench equals_value "rt-bench: --maps: unknown map 'none' .*${_exit2}" --frames=3 --maps=none)
qiwarp_cli_rule(rt-bench integer_fraction "rt-bench: --frames: wants an integer in 1..100000, got '2.7' ${_exit2}"
  --frames 2.7)
qiwarp_cli_rule(rt-bench trailing_text "rt-bench: --frames: wants an integer in 1..100000, got '1e-4abc' ${_exit2}"
  --frames=1e-4abc)
qiwarp_cli_rule(rt-bench nan "rt-bench: --threads: wants an integer in 1..256, got 'nan' ${_exit2}" --threads nan)
qiwarp_cli_rule(rt-bench flag_value "rt-bench: --json takes no value, got '--json=1' ${_exit2}" --json=1)
qiwarp_cli_rule(rt-bench before_files "rt-bench: --kernels: unknown kernel 'bicubic' \\(have: .*${_exit2}"
  --quality ${_none}.png --kernel bicubic)
qiwarp_cli_rule(rt-bench grey "rt-bench: --targets: SIMD target 'NONE' .*${_exit2}" --formats grey,gray8 --targets NONE)

# rt-quality: no numbers; names and flags by the same rules, before any image is read.
qiwarp_cli_rule(rt-quality equals_value "rt-quality: --kernels: unknown kernel 'bicubic' \\(have: .*${_exit2}"
  --images=${_none}.png --kernels=bicubic)
qiwarp_cli_rule(rt-quality flag_value "rt-quality: --fast takes no value, got '--fast=yes' ${_exit2}" --fast=yes)
qiwarp_cli_rule(rt-quality compare_arity "rt-quality: --compare needs REFERENCE and IMAGE ${_exit2}"
  --compare ${_none}.png)

# qi-design: a real in (0, 0.5], integers, before any directory is looked at.
qiwarp_cli_rule(qi-design equals_value "qi-design: --d: wants a number in \\(0, 0.5\\], got '0.7' ${_exit2}"
  --out-dir=${_none} --d=0.7)
qiwarp_cli_rule(qi-design trailing_text "qi-design: --d: wants a number in \\(0, 0.5\\], got '1e-4abc' ${_exit2}"
  --d 1e-4abc)
qiwarp_cli_rule(qi-design nan "qi-design: --d: wants a number in \\(0, 0.5\\], got 'nan' ${_exit2}" --d nan)
qiwarp_cli_rule(qi-design integer_fraction "qi-design: --starts: wants an integer in 1..100000, got '2.7' ${_exit2}"
  --starts=2.7)
qiwarp_cli_rule(qi-design flag_value "qi-design: --fast takes no value, got '--fast=1' ${_exit2}" --fast=1)

# meshfix-vol: positive reals and integers, checked before IN is read.
qiwarp_cli_rule(meshfix-vol equals_value "meshfix-vol: --stop-after: wants surface or tets, got 'omega' ${_exit2}"
  ${_none}.obj -o ${_none}.mesh --time-step=2e-4 --stop-after=omega)
qiwarp_cli_rule(meshfix-vol trailing_text "meshfix-vol: --time-step: wants a number > 0, got '1e-4abc' ${_exit2}"
  ${_none}.obj -o ${_none}.mesh --time-step 1e-4abc)
qiwarp_cli_rule(meshfix-vol nan "meshfix-vol: --omega-seconds: wants a number > 0, got 'nan' ${_exit2}"
  ${_none}.obj -o ${_none}.mesh --omega-seconds=nan)
qiwarp_cli_rule(meshfix-vol integer_fraction "meshfix-vol: --max-steps: wants an integer in 1..100000000, got '2.7' ${_exit2}"
  ${_none}.obj -o ${_none}.mesh --max-steps 2.7)
qiwarp_cli_rule(meshfix-vol flag_value "meshfix-vol: --binary takes no value, got '--binary=1' ${_exit2}"
  ${_none}.obj -o ${_none}.mesh --binary=1)
qiwarp_cli_rule(meshfix-vol check_equals "meshfix-vol --check: unreadable: .*exit 2"
  --check=${_none}.mesh --against=${_none}.obj)

# meshfix-check: --against=IN, a second OUT refused.
qiwarp_cli_rule(meshfix-check equals_value "meshfix-check: unexpected argument '${_none}.b' .*${_exit2}"
  ${_none}.a --against=${_none}.obj ${_none}.b)
qiwarp_cli_rule(meshfix-check missing_value "meshfix-check: --against needs a value \\(IN\\) ${_exit2}"
  ${_none}.mesh --against)

# meshfix-vol-apps: vertex indices are integers, before MESH is read.
qiwarp_cli_rule(meshfix-vol-apps equals_value "meshfix-vol-apps: --handle: wants an integer in 0..2147483647, got '2.7' ${_exit2}"
  ${_none}.mesh -o ${_none}.vtk --geodesic-from=0,1 --handle=1,2.7)
qiwarp_cli_rule(meshfix-vol-apps trailing_text "meshfix-vol-apps: --geodesic-from: wants an integer in 0..2147483647, got '1e-4abc' ${_exit2}"
  ${_none}.mesh -o ${_none}.vtk --geodesic-from 1e-4abc)

# rt-warp: the same rules, and OpenCV's names where they mean the same; no OpenCV kernel names.
qiwarp_cli_rule(rt-warp equals_value "rt-warp: --repeat: wants an integer in 1..100000, got '2.7' ${_exit2}"
  --rotate=12 --border=reflect101 --repeat=2.7 ${_none}.png ${_none}-out.png)
qiwarp_cli_rule(rt-warp trailing_text "rt-warp: --rotate: wants a finite number, got '1e-4abc' ${_exit2}"
  --rotate 1e-4abc ${_none}.png ${_none}-out.png)
qiwarp_cli_rule(rt-warp nan "rt-warp: --alpha: wants a number in 0..1, got 'nan' ${_exit2}"
  --undistort ${_none}.yml --alpha=nan ${_none}.png ${_none}-out.png)
qiwarp_cli_rule(rt-warp integer_fraction "rt-warp: --threads: wants an integer in 1..256, got '2.7' ${_exit2}"
  --threads 2.7 ${_none}.png ${_none}-out.png)
qiwarp_cli_rule(rt-warp flag_value "rt-warp: --quiet takes no value, got '--quiet=1' ${_exit2}"
  --quiet=1 ${_none}.png ${_none}-out.png)
qiwarp_cli_rule(rt-warp opencv_border_names "rt-warp: --png-level: wants an integer in 0..9, got '10' ${_exit2}"
  --border reflect --border replicate --border reflect101 --png-level 10 ${_none}.png ${_none}-out.png)
qiwarp_cli_rule(rt-warp kernel_bicubic "rt-warp: unknown kernel 'bicubic'.*sacht-quadratic.*exit 2"
  --kernel bicubic ${_none}.png ${_none}-out.png)
qiwarp_cli_rule(rt-warp border_default "--border MODE .*\\[constant\\].*exit 0" --help)

# rt-camera: the same rules; the warp settings' rows parse as the element's properties do.
qiwarp_cli_rule(rt-camera equals_value "rt-camera: --frames: wants an integer in 1..[0-9]+, got '2.5' ${_exit2}"
  --source=file:${_none}.png --border=replicate --frames=2.5)
qiwarp_cli_rule(rt-camera trailing_text "rt-camera: --fill: wants a number in .*, got '1e-4abc' ${_exit2}"
  --source file:${_none}.png --fill 1e-4abc)
qiwarp_cli_rule(rt-camera nan "rt-camera: --fps: wants a number in \\(0, 10000\\], got 'nan' ${_exit2}"
  --source file:${_none}.png --fps=nan)
qiwarp_cli_rule(rt-camera integer_fraction "rt-camera: --threads: wants an integer in 1..256, got '2.7' ${_exit2}"
  --threads=2.7)
qiwarp_cli_rule(rt-camera flag_value "rt-camera: --loop takes no value, got '--loop=1' ${_exit2}" --loop=1)
qiwarp_cli_rule(rt-camera kernel_bicubic "rt-camera: --kernel: unknown kernel 'bicubic' \\(have: .*exit 2"
  --kernel bicubic)
qiwarp_cli_rule(rt-camera undistort_alias "rt-camera: --threads: wants an integer .*exit 2"
  --undistort=${_none}.yml --threads 0)
# gray8 and grey name the same capture format; a still image repeats until --frames.
set(_still /usr/lib/python3/dist-packages/skimage/data/camera.png)  # python3-skimage (install-deps.sh)
if(EXISTS ${_still})
  qiwarp_cli_rule(rt-camera still_image_repeats "rt-camera: 5 frames in .*exit 0"
    --source file:${_still} --warp rotate:3 --frames 5 --sink null --quiet)
endif()
qiwarp_cli_rule(rt-camera format_gray8 "rt-camera: 2 frames in .*exit 0"
  --source synthetic --size 320x240 --format gray8 --warp rotate:3 --frames 2 --quiet)
qiwarp_cli_rule(rt-camera format_grey "rt-camera: 2 frames in .*exit 0"
  --source synthetic --size 320x240 --format grey --warp rotate:3 --frames 2 --quiet)

# The output rule (rt_resample/atomic_output.h, issue #17) on every tool that writes files: a
# rerun into an existing output exits 2 and keeps it, --overwrite replaces it, the input is never
# an output (also through a symlink or a hard link), a failed run leaves no output and no
# temporary file (output_rules.cmake).
function(qiwarp_output_rules tool name)
  if(NOT TARGET ${tool})
    return()
  endif()
  add_test(NAME outputs.${tool}.${name}
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:${tool}> -DDIR=${CMAKE_CURRENT_BINARY_DIR}/outputs/${tool}.${name}
                   ${ARGN} -P ${CMAKE_CURRENT_SOURCE_DIR}/output_rules.cmake)
  set_tests_properties(outputs.${tool}.${name} PROPERTIES LABELS cli TIMEOUT 600)
endfunction()
set(_skimage /usr/lib/python3/dist-packages/skimage/data)  # python3-skimage (install-deps.sh)
if(EXISTS ${_skimage}/camera.png)
  qiwarp_output_rules(rt-warp image -DIN=${_skimage}/camera.png -DIN_NAME=in.png -DOUT_NAME=out.png
    "-DARGS=--quiet,--rotate,3,{IN},{OUT}" -DFSIZE_FAIL=ON)
  # A Y4M file (written whole at the end); a source that fails after two frames leaves nothing.
  qiwarp_output_rules(rt-camera y4m -DIN=${_skimage}/camera.png -DIN_NAME=in.png -DOUT_NAME=out.y4m
    "-DARGS=--source,file:{IN},--warp,rotate:3,--frames,2,--quiet,--sink,y4m:{OUT}" -DTRUNC_Y4M=trunc.y4m
    "-DLATE_FAIL_ARGS=--source,file:{DIR}/trunc.y4m,--warp,rotate:3,--quiet,--sink,y4m:{OUT}")
  # A PNG sequence: each file whole; the first one decides before any work.
  qiwarp_output_rules(rt-camera png -DIN=${_skimage}/camera.png -DIN_NAME=in.png -DOUT_NAME=f_%03d.png
    -DCHECK=f_000.png -DREFUSE_INPUT=OFF
    "-DARGS=--source,file:{IN},--warp,rotate:3,--frames,2,--quiet,--sink,png:{OUT}")
endif()
if(EXISTS ${_skimage}/chessboard_GRAY.png)
  qiwarp_output_rules(rt-quality results -DIN=${_skimage}/chessboard_GRAY.png -DIN_NAME=in.png -DOUT_NAME=res
    -DCHECK=res/quality.md -DREFUSE_INPUT=OFF -DPRE_FILES=blocker -DFAIL_OUT=blocker/res
    "-DARGS=--fast,--kernels,sacht-linear,--images,{IN},--out,{OUT}")
endif()
qiwarp_output_rules(qi-design kernels -DOUT_NAME=k -DPRE_DIRS=k -DCHECK=k/qi_kernels.h -DFAIL_EXIT=2
  "-DARGS=--no-optimize,--quiet,--out-dir,{OUT}")
qiwarp_output_rules(meshfix-vol surface -DIN=${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj -DIN_NAME=in.obj
  -DOUT_NAME=u0.obj "-DARGS={IN},-o,{OUT},--stop-after,surface,-q" -DFSIZE_FAIL=ON)
qiwarp_output_rules(meshfix-vol-apps geodesic -DIN=${CMAKE_BINARY_DIR}/tests/meshfix_vol_map/apps_demo/omega.mesh
  -DIN_NAME=in.mesh -DOUT_NAME=g.vtk "-DARGS={IN},-o,{OUT},--geodesic-from=0" -DFSIZE_FAIL=ON)
if(TEST outputs.meshfix-vol-apps.geodesic)
  set_tests_properties(outputs.meshfix-vol-apps.geodesic PROPERTIES FIXTURES_REQUIRED meshfix_vol_apps_demo)
endif()

include(resource_limits.cmake)  # every tool x every kind of hostile input it reads
# One --overwrite help line in every tool that writes files (rt_resample::cli::kOverwriteHelp).
foreach(tool rt-warp rt-camera rt-quality qi-design meshfix-vol meshfix-vol-apps)
  qiwarp_cli_rule(${tool} overwrite_help
    "--overwrite +replace existing output files \\(without it a run whose output exists is[ \r\n]+refused[ \r\n]+before any work: exit 2\\).*exit 0"
    --help)
endforeach()
