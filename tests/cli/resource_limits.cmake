# Resource limits (issue #17), one table: every tool, given each kind of malformed or oversized
# file it reads, exits 1 or 2 with a message, within 300 MB of address space (ulimit -v, so an
# allocation of the declared size fails as std::bad_alloc instead of giving the message), and
# leaves no output file. TIMEOUT 10 is a hang guard, not a speed assertion. Included by
# tests/cli/CMakeLists.txt; the hostile files are written by make_hostile_inputs.py (a fixture),
# the malformed meshes are tests/meshfix_vol/malformed/.
set(_h ${CMAKE_CURRENT_BINARY_DIR}/hostile)
set(_m ${CMAKE_CURRENT_SOURCE_DIR}/../meshfix_vol/malformed)
set(_coil ${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj)
set(_lim ${CMAKE_CURRENT_SOURCE_DIR}/../meshfix_vol_map/limits)  # meshfix-check --max-elements
add_test(NAME limits.make_inputs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/make_hostile_inputs.py ${_h})
set_tests_properties(limits.make_inputs PROPERTIES FIXTURES_SETUP qiwarp_hostile_inputs LABELS cli)

# TOOL | CASE | ARGS (comma-separated; @H@ the hostile files, @M@ the malformed meshes, @O@ this
# row's output path, which must not exist afterwards) | EXIT | MESSAGE (a part of stderr)
set(_small @H@/small.pgm)
set(_cam_y4m --frames,1,--quiet,--sink,y4m:@O@)
set(_limits
  # Images declaring 100000 x 100000 (JPEG: 65500 x 65500) in a few bytes: refused from the header.
  "rt-warp|png|@H@/big.png,@O@|1|100000x100000 is too large"
  "rt-warp|pgm|@H@/big.pgm,@O@|1|100000x100000 is too large"
  "rt-warp|pfm|@H@/big.pfm,@O@|1|100000x100000 is too large"
  "rt-warp|jpeg|@H@/big.jpg,@O@|1|65500x65500 is too large"
  "rt-camera|png|--source,file:@H@/big.png,${_cam_y4m}|1|100000x100000 is too large"
  "rt-camera|pgm|--source,file:@H@/big.pgm,${_cam_y4m}|1|100000x100000 is too large"
  "rt-camera|pfm|--source,file:@H@/big.pfm,${_cam_y4m}|1|100000x100000 is too large"
  "rt-camera|jpeg|--source,file:@H@/big.jpg,${_cam_y4m}|1|65500x65500 is too large"
  "rt-quality|png|--images,@H@/big.png,--out,@O@|1|100000x100000 is too large"
  "rt-quality|pgm|--compare,@H@/big.pgm,${_small}|1|100000x100000 is too large"
  "rt-quality|pfm|--compare,${_small},@H@/big.pfm|1|100000x100000 is too large"
  "rt-quality|jpeg|--compare,@H@/big.jpg,${_small}|1|65500x65500 is too large"
  "rt-bench|png|--quality,@H@/big.png|1|100000x100000 is too large"
  "rt-bench|pfm|--quality,@H@/big.pfm|1|100000x100000 is too large"
  # Map files declaring 100000 x 100000 positions.
  "rt-warp|map_pfm|--remap,@H@/big_map.pfm,${_small},@O@|1|a 100000x100000 map is larger than the 268435456-pixel limit"
  "rt-warp|map_npy|--remap,@H@/big_map.npy,${_small},@O@|1|a 100000x100000 map is larger than the 268435456-pixel limit"
  # Calibrations nested 50,000 levels deep, and one without end (/dev/zero).
  "rt-warp|calib_deep_yaml|--undistort,@H@/deep.yml,${_small},@O@|1|nested deeper than 64 levels"
  "rt-warp|calib_deep_json|--undistort,@H@/deep.json,${_small},@O@|1|nested deeper than 64 levels"
  "rt-warp|calib_dev_zero|--undistort,/dev/zero,${_small},@O@|1|larger than 16 MB"
  "rt-camera|calib_deep_yaml|--source,synthetic,--size,256x8,--calib,@H@/deep.yml,${_cam_y4m}|1|nested deeper than 64 levels"
  "rt-camera|calib_deep_json|--source,synthetic,--size,256x8,--calib,@H@/deep.json,${_cam_y4m}|1|nested deeper than 64 levels"
  "rt-camera|calib_dev_zero|--source,synthetic,--size,256x8,--calib,/dev/zero,${_cam_y4m}|1|larger than 16 MB"
  # A Y4M stream declaring 16384 x 16384 frames.
  "rt-camera|y4m|--source,file:@H@/big.y4m,${_cam_y4m}|1|frames are over the limit of 200000000 pixels"
  # Surface meshes with a huge element count (PLY 1e12 vertices, OFF 1e12, binary STL 2^32-1
  # triangles in 84 bytes), an element of 4e18 entries without properties.
  "meshfix-vol|ply|@M@/huge_count.ply,-o,@O@,-q|1|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-vol|off|@M@/huge_count.off,-o,@O@,-q|1|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-vol|ply_empty_element|@M@/empty_element.ply,-o,@O@,-q|1|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-vol|stl|@H@/big.stl,-o,@O@,-q|1|neither ascii nor binary STL"
  "meshfix-check|against_ply|@M@/one_tet.mesh,--against,@M@/huge_count.ply|2|the PLY header declares more data than the file holds"
  "meshfix-check|against_ply_empty_element|@M@/one_tet.mesh,--against,@M@/empty_element.ply|1|INVALID"
  # Tet meshes (meshfix-vol --check, meshfix-check, meshfix-vol-apps) with counts near INT64_MAX.
  "meshfix-vol|check_vtk|--check,@H@/big.vtk,--against,${_coil}|2|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-vol|check_node|--check,@H@/big.node,--against,${_coil}|2|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-vol|check_mesh|--check,@H@/big.mesh,--against,${_coil}|2|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-vol|check_msh|--check,@H@/big.msh,--against,${_coil}|2|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-check|vtk|@H@/big.vtk,--against,${_coil}|2|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-check|node|@H@/big.node,--against,${_coil}|2|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-check|mesh|@H@/big.mesh,--against,${_coil}|2|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-check|msh|@H@/big.msh,--against,${_coil}|2|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-vol-apps|vtk|@H@/big.vtk,-o,@O@,--geodesic-from=0|2|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-vol-apps|node|@H@/big.node,-o,@O@,--geodesic-from=0|2|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-vol-apps|mesh|@H@/big.mesh,-o,@O@,--geodesic-from=0|2|declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-vol-apps|msh|@H@/big.msh,-o,@O@,--geodesic-from=0|2|declared, more than the limit of 50000000 (--max-elements)"
  # meshfix-check --max-elements (default 50M, as meshfix-vol's): 60M nodes declared (a plain
  # count above the limit, not an overflow), 10^12 OFF vertices in IN; the one-tet mesh (4
  # vertices, 4 triangles, 1 tet) passes at 4 and is refused at 3, also through meshfix-vol --check.
  "meshfix-check|max_elements_default|${_lim}/huge_nodes.msh,--against,${_lim}/one_tet.off|2|60000000 nodes declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-check|max_elements_default_in|${_lim}/one_tet.mesh,--against,@M@/huge_count.off|2|1000000000000 vertices declared, more than the limit of 50000000 (--max-elements)"
  "meshfix-check|max_elements_4|${_lim}/one_tet.mesh,--against,${_lim}/one_tet.off,--max-elements=4|0|VALID: 1 tets, 4 vertices"
  "meshfix-check|max_elements_3|${_lim}/one_tet.mesh,--against,${_lim}/one_tet.off,--max-elements=3|2|one_tet.mesh: 4 vertices declared, more than the limit of 3 (--max-elements)"
  "meshfix-vol|check_max_elements_3|--check,${_lim}/one_tet.mesh,--against,${_lim}/one_tet.off,--max-elements=3|2|4 vertices declared, more than the limit of 3 (--max-elements)"
  "meshfix-check|max_elements_0|${_lim}/one_tet.mesh,--against,${_lim}/one_tet.off,--max-elements=0|2|--max-elements: wants an integer in 1..2000000000, got '0'"
)
set(_out_ext_rt-warp .png)
set(_out_ext_rt-camera .y4m)
set(_out_ext_rt-quality "")
set(_out_ext_meshfix-vol .mesh)
set(_out_ext_meshfix-vol-apps .vtk)
foreach(_row ${_limits})
  string(REPLACE "|" ";" _f "${_row}")
  list(GET _f 0 _tool)
  list(GET _f 1 _case)
  list(GET _f 2 _args)
  list(GET _f 3 _exit)
  list(GET _f 4 _msg)
  if(NOT TARGET ${_tool})
    continue()
  endif()
  set(_out ${_h}/out/${_tool}.${_case}${_out_ext_${_tool}})
  string(REPLACE "," ";" _args "${_args}")
  string(REPLACE "@H@" "${_h}" _args "${_args}")
  string(REPLACE "@M@" "${_m}" _args "${_args}")
  string(REPLACE "@O@" "${_out}" _args "${_args}")
  add_test(NAME limits.${_tool}.${_case}
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:${_tool}> "-DARGS=${_args}" -DEXPECT=${_exit}
            "-DEXPECT_MESSAGE=${_msg}" "-DABSENT=${_out}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/../meshfix_vol/expect_bounded.cmake)
  set_tests_properties(limits.${_tool}.${_case} PROPERTIES LABELS "cli;limits" TIMEOUT 10
                       FIXTURES_REQUIRED qiwarp_hostile_inputs)
endforeach()
