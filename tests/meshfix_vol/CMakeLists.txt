qiwarp_add_doctest(NAME meshfix_vol_tests
  SOURCES cgal_tetgen_smoke_test.cpp mesh_io_test.cpp check_input_test.cpp self_intersections_test.cpp omega_test.cpp
  LIBS meshfix_vol meshfix_vol_map  # meshfix_vol_map: both OFF readers compared (mesh_io_test), Ω (omega_test)
  LABELS meshfix_vol)

# --repair's steps (issue #16): fold, hole, soup, degenerate faces, a valid mesh left alone.
qiwarp_add_doctest(NAME meshfix_vol_repair_tests
  SOURCES repair_test.cpp
  LIBS meshfix_vol
  LABELS meshfix_vol)

# The pipeline suite (forward + reverse flow + TetGen on generated and packaged shapes).
qiwarp_add_doctest(NAME meshfix_vol_pipeline_tests
  SOURCES pipeline_test.cpp
  LIBS meshfix_vol
  LABELS meshfix_vol)

# The tool's contract: end to end onto the input, checked by the independent validator; never an
# inverted mesh at OUT (a budget too small for Ω leaves OUT alone, writes OUT.invalid.mesh, exit 1);
# never overwrite the input.
set(_mf_data ${CMAKE_CURRENT_BINARY_DIR}/cli)
file(MAKE_DIRECTORY ${_mf_data})
add_test(NAME meshfix_vol_cli_end_to_end
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol>
          -DIN=${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj
          -DOUT=${_mf_data}/e2e.mesh -DREPORT=${_mf_data}/e2e.json -DEXPECT=valid
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.cmake)
add_test(NAME meshfix_vol_cli_omega_budget_exhausted
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol>
          -DIN=${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj
          -DOUT=${_mf_data}/budget.mesh -DREPORT=${_mf_data}/budget.json -DOMEGA_SECONDS=1e-9
          -DEXTRA_ARGS=--no-advance  # from Ψ's U_0 the coil needs the homotopy (advanced: maps at once)
          -DEXPECT=invalid -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.cmake)
set_tests_properties(meshfix_vol_cli_end_to_end meshfix_vol_cli_omega_budget_exhausted PROPERTIES
  LABELS meshfix_vol)
add_test(NAME meshfix_vol_cli_refuses_overwrite
  COMMAND meshfix-vol ${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj
          -o ${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj --stop-after surface)
set_tests_properties(meshfix_vol_cli_refuses_overwrite PROPERTIES LABELS meshfix_vol
  PASS_REGULAR_EXPRESSION "is the input file; refusing to overwrite it")
# SIGTERM mid-run (issue #17): sent once the progress shows the run past the check, it ends the
# process by the signal and leaves no OUT, no report, no temporary file.
add_test(NAME meshfix_vol_cli_sigterm_mid_run
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sigterm_mid_run.py $<TARGET_FILE:meshfix-vol>
          ${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj ${_mf_data}/sigterm)
set_tests_properties(meshfix_vol_cli_sigterm_mid_run PROPERTIES LABELS meshfix_vol TIMEOUT 300
  PASS_REGULAR_EXPRESSION "sigterm-ok")
add_test(NAME meshfix_vol_cli_tets
  COMMAND meshfix-vol ${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj -o ${_mf_data}/coil.vtk
          --stop-after tets --report ${_mf_data}/coil.json -q --overwrite)  # reruns into its outputs
set_tests_properties(meshfix_vol_cli_tets PROPERTIES LABELS meshfix_vol
  PASS_REGULAR_EXPRESSION "tets, [0-9]+ vertices, 0 flipped")

# Public closed meshes from the Debian package libcgal-demo (CGAL's data archive): the bull as
# shipped (it self-intersects), the bull, cow and elephant decimated by the tests until they do;
# the elk as shipped (a fold and a flap, the repair_elk case below); the camel as shipped (below);
# the pig and blobby_3cc as shipped (repair cases below).
set(_mf_tar /usr/share/doc/libcgal-dev/data.tar.gz)
set(_mf_pkg ${CMAKE_CURRENT_BINARY_DIR}/cgal_data)
if(EXISTS ${_mf_tar} AND NOT EXISTS ${_mf_pkg}/data/meshes/ChineseDragon-10kv.off)
  file(MAKE_DIRECTORY ${_mf_pkg})
  execute_process(COMMAND ${CMAKE_COMMAND} -E tar xzf ${_mf_tar} data/meshes/elephant.off data/meshes/bull.off data/meshes/cow.off
                          data/meshes/elk.off data/meshes/camel.off data/meshes/blobby-shuffled.off
                          data/meshes/pig.stl data/meshes/blobby_3cc.off
                          data/meshes/corner_poly.off data/meshes/ChineseDragon-10kv.off
                  WORKING_DIRECTORY ${_mf_pkg} RESULT_VARIABLE _mf_rc)
endif()
target_compile_definitions(meshfix_vol_pipeline_tests PRIVATE
  MESHFIX_PACKAGED_MESHES="${_mf_pkg}/data/meshes")

# CGAL's camel as shipped (19,536 faces, 20 intersecting pairs, valid input): from Ψ's U_0 the
# map stalled at s = 0.58 for the whole budget (issue #16: the homotopy carried every boundary
# vertex from U_0, which Ψ leaves short of the input everywhere); from the advance stage's start
# it maps (advance_towards_input.h).
add_test(NAME meshfix_vol_cli_camel
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol> -DIN=${_mf_pkg}/data/meshes/camel.off
          -DOUT=${_mf_data}/camel.mesh -DREPORT=${_mf_data}/camel.json -DEXPECT=valid
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.cmake)
set_tests_properties(meshfix_vol_cli_camel PROPERTIES LABELS meshfix_vol TIMEOUT 900)

# The tool on decimated public meshes (the suite's decimation, written by meshfix-vol-decimate):
# the cow decimated to 1000 faces is valid self-intersecting input and maps end to end; the bull
# decimated to 750 faces encloses a sliver of winding number -1 (two folded sheets), for which no
# tet mesh with positive tets exists: rejected at the check, and with --allow-negative-winding
# the map fails with that explanation (OUT.invalid.mesh, exit 1).
add_test(NAME meshfix_vol_decimate_cow1000
  COMMAND meshfix-vol-decimate ${_mf_pkg}/data/meshes/cow.off ${_mf_data}/cow1000.off 1000)
add_test(NAME meshfix_vol_decimate_bull750
  COMMAND meshfix-vol-decimate ${_mf_pkg}/data/meshes/bull.off ${_mf_data}/bull750.off 750)
set_tests_properties(meshfix_vol_decimate_cow1000 meshfix_vol_decimate_bull750 PROPERTIES
  FIXTURES_SETUP meshfix_vol_decimated LABELS meshfix_vol)
add_test(NAME meshfix_vol_cli_decimated_cow
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol> -DIN=${_mf_data}/cow1000.off
          -DOUT=${_mf_data}/cow1000.mesh -DREPORT=${_mf_data}/cow1000.json -DEXPECT=valid
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.cmake)
add_test(NAME meshfix_vol_cli_bull750_ill_posed
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol> -DIN=${_mf_data}/bull750.off
          -DOUT=${_mf_data}/bull750.mesh -DREPORT=${_mf_data}/bull750.json -DEXPECT=ill_posed
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.cmake)
add_test(NAME meshfix_vol_cli_bull750_forced
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol> -DIN=${_mf_data}/bull750.off
          -DOUT=${_mf_data}/bull750f.mesh -DREPORT=${_mf_data}/bull750f.json -DEXPECT=invalid
          -DEXTRA_ARGS=--allow-negative-winding "-DEXPECT_MESSAGE=no valid map exists: V_0 encloses a region of winding number -1"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.cmake)
set_tests_properties(meshfix_vol_cli_decimated_cow meshfix_vol_cli_bull750_ill_posed meshfix_vol_cli_bull750_forced
  PROPERTIES FIXTURES_REQUIRED meshfix_vol_decimated LABELS meshfix_vol)

# Test-only helper: writes the --repair test inputs (repair_cases.h) for the CLI tests below.
add_executable(meshfix-vol-repair-cases repair_cases_main.cpp)
target_link_libraries(meshfix-vol-repair-cases PRIVATE meshfix_vol)
qiwarp_target_warnings(meshfix-vol-repair-cases)

add_test(NAME meshfix_vol_repair_cases COMMAND meshfix-vol-repair-cases ${_mf_data})
set_tests_properties(meshfix_vol_repair_cases PROPERTIES FIXTURES_SETUP meshfix_vol_repair_inputs LABELS meshfix_vol)
# Each input rejected without --repair (the message says what --repair does), repaired and meshed
# end to end to VALID against <stem>.repaired.off; a fold beyond --max-repair-displacement, and a
# hole beyond --max-hole-edges, are refused with their size; a valid input is left bit for bit.
set(_mf_repair_cases
  "fold|fold.off|valid|--repair would unfold 1 fold ("
  "torus_fold|torus_fold.off|valid|--repair would unfold 1 fold ("  # genus 1 (a handle)
  "hole|hole.off|valid|--repair welds duplicate vertices, drops degenerate and duplicate faces and fills small holes"
  "soup|soup.stl|valid|repeats a vertex (degenerate face) (--repair welds"
  "deep_fold|deep_fold.off|refused|mean edges across) within --max-repair-displacement 1 mean edges"
  "tight_fold|fold.off|refused|within --max-repair-displacement 0.1 mean edges|--max-repair-displacement=0.1"
  "big_hole|hole.off|refused|a hole of 4 edges|--max-hole-edges=3"
  "sphere|sphere.off|same|"
  "inside_out|inside_out.off|valid|(--repair reorients an inside-out component that lies inside no other)"
  "bull750|bull750.off|valid|--repair would unfold 1 fold ("  # a real fold (decimated bull)
  # CGAL's elk as shipped: a fold, and a flap (face 2611) that makes its 3 intersecting pairs;
  # Ω used to stall at s = 0.857 for the whole budget, now the repaired elk maps directly.
  "elk|${_mf_pkg}/data/meshes/elk.off|valid|--repair would unfold 1 fold ("
  # CGAL's blobby-shuffled as shipped: half its faces written with the other winding; the hole
  # step used to refuse it (CGAL cannot build the mesh), now the face orientation step flips them.
  "shuffled|${_mf_pkg}/data/meshes/blobby-shuffled.off|valid|--repair flips such faces to agree with their neighbours"
  # CGAL's pig as shipped (STL, 16,848 faces): 410 holes, mostly single missing triangles; at 14
  # vertices every other triangle is missing and the border passes the vertex two or three times,
  # which CGAL's hole filling cannot triangulate (the repair used to refuse it).
  "pig|${_mf_pkg}/data/meshes/pig.stl|valid|(--repair fills holes of up to --max-hole-edges edges)"
  # CGAL's blobby_3cc as shipped: three blobs through each other (240 pairs, all between two of
  # them; each blob alone is embedded) and 4 holes. cMCF left 2752 pairs after 5000 steps; now each
  # blob is tetrahedralized on its own, without a flow (tetrahedralize_components.h).
  "blobby_3cc|${_mf_pkg}/data/meshes/blobby_3cc.off|valid|(--repair fills holes of up to --max-hole-edges edges)"
  # CGAL's ChineseDragon-10kv as shipped (19,996 faces, 2 holes): all 9 of its intersecting pairs
  # are at flaps and crumpled vertices (crumpled_vertices.h); Ω used to stop at s = 0.34 after
  # 60 s, now the repaired dragon is intersection-free and maps directly.
  "dragon|${_mf_pkg}/data/meshes/ChineseDragon-10kv.off|valid|(--repair fills holes of up to --max-hole-edges edges)")
foreach(_case ${_mf_repair_cases})
  string(REPLACE "|" ";" _f "${_case}")
  list(GET _f 0 _name)
  list(GET _f 1 _in)
  list(GET _f 2 _expect)
  list(GET _f 3 _msg)
  set(_extra "")
  list(LENGTH _f _n)
  if(_n GREATER 4)
    list(GET _f 4 _extra)
  endif()
  set(_moved "")  # the fold's vertices move: --check against IN names the displacement
  if(_name MATCHES "fold|bull750|elk|dragon")
    set(_moved -DMOVED=1)
  endif()
  if(_name STREQUAL "blobby_3cc")
    set(_moved -DEXPECT_APART=3)
  endif()
  if(NOT IS_ABSOLUTE "${_in}")
    set(_in ${_mf_data}/${_in})
  endif()
  add_test(NAME meshfix_vol_cli_repair_${_name}
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol> -DIN=${_in}
            -DOUT=${_mf_data}/repair_${_name}.mesh -DEXPECT=${_expect} "-DEXPECT_MESSAGE=${_msg}" "-DEXTRA_ARGS=${_extra}"
            ${_moved} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_repair.cmake)
  set_tests_properties(meshfix_vol_cli_repair_${_name} PROPERTIES
    FIXTURES_REQUIRED "meshfix_vol_repair_inputs;meshfix_vol_decimated" LABELS meshfix_vol)
endforeach()

# Test-only helper: writes the suite's decimated inputs (decimate.h) as files, for running them
# through meshfix-vol by hand and for the CLI test on the decimated bull.
add_executable(meshfix-vol-decimate decimate_main.cpp)
target_link_libraries(meshfix-vol-decimate PRIVATE meshfix_vol)
qiwarp_target_warnings(meshfix-vol-decimate)

# Issue #17: a header declaring more elements than --max-elements (default 50M) or than the file
# holds fails at once with a message, within 300 MB of address space: the malformed/ files are
# rows of the resource-limit table (tests/cli/resource_limits.cmake); here the option itself.
set(_mf_bad ${CMAKE_CURRENT_SOURCE_DIR}/malformed)
add_test(NAME meshfix_vol_cli_max_elements_option
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol>
          "-DARGS=${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj;-o;${_mf_data}/maxel.mesh;-q;--max-elements=100"
          -DEXPECT=1 "-DEXPECT_MESSAGE=more than the limit of 100 (--max-elements)" "-DABSENT=${_mf_data}/maxel.mesh"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_bounded.cmake)
set_tests_properties(meshfix_vol_cli_max_elements_option PROPERTIES LABELS meshfix_vol)

# Issue #17: nan, infinite, negative and partly numeric option values are usage errors (exit 2,
# the option named), before any input is read (the shared CLI module's strict numbers).
set(_mf_bad_opts
  "--time-step=nan|--time-step: wants a number > 0, got 'nan'"
  "--time-step=0|--time-step: wants a number > 0, got '0'"
  "--tolerance=-1|--tolerance: wants a number >= 0, got '-1'"
  "--max-volume=nan|--max-volume: wants a number >= 0, got 'nan'"
  "--relaxation-steps=-5|--relaxation-steps: wants an integer in 0..100000000, got '-5'"
  "--omega-seconds=inf|--omega-seconds: wants a number > 0, got 'inf'"
  "--inertia=nan|--inertia: wants a number >= 0, got 'nan'"
  "--repulsion=-inf|--repulsion: wants a number >= 0, got '-inf'"
  "--margin=1e-4abc|--margin: wants a number >= 0, got '1e-4abc'"
  "--max-steps=2.5|--max-steps: wants an integer in 1..100000000, got '2.5'"
  "--radius-edge=nan|--radius-edge: wants a number >= 0, got 'nan'"
  "--max-elements=0|--max-elements: wants an integer in 1..2000000000, got '0'")
set(_mf_i 0)
foreach(_case ${_mf_bad_opts})
  string(REPLACE "|" ";" _pair "${_case}")
  list(GET _pair 0 _opt)
  list(GET _pair 1 _msg)
  math(EXPR _mf_i "${_mf_i} + 1")
  add_test(NAME meshfix_vol_cli_bad_option_${_mf_i}
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol>
            "-DARGS=${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj;-o;${_mf_data}/badopt.mesh;${_opt}"
            -DEXPECT=2 "-DEXPECT_MESSAGE=${_msg}" "-DABSENT=${_mf_data}/badopt.mesh"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_bounded.cmake)
  set_tests_properties(meshfix_vol_cli_bad_option_${_mf_i} PROPERTIES LABELS meshfix_vol)
endforeach()

# Issue #17: a vertex at 1e9 beside unit edges crashed TetGen after the flows, blamed on the
# reverse flow; now refused at the check (exit 1) with the reason, and nothing is written.
add_test(NAME meshfix_vol_cli_far_vertex
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol> "-DARGS=${_mf_bad}/far_vertex.off;-o;${_mf_data}/far.mesh;-q"
          -DEXPECT=1 "-DEXPECT_MESSAGE=below TetGen's relative tolerance of 1e-08"
          "-DABSENT=${_mf_data}/far.mesh;${_mf_data}/far.invalid.mesh"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_bounded.cmake)
set_tests_properties(meshfix_vol_cli_far_vertex PROPERTIES LABELS meshfix_vol)

# Issues #16/#17: atomic, non-destructive outputs and a report for every run (cli_outputs.cmake).
add_test(NAME meshfix_vol_cli_outputs
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol>
          -DIN=${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj -DBAD=${_mf_bad}/far_vertex.off
          -DDIR=${_mf_data}/outputs -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_outputs.cmake)
set_tests_properties(meshfix_vol_cli_outputs PROPERTIES LABELS meshfix_vol)

# meshfix-vol --batch (issue #16 part 3, batch_cli.py): a folder of two good meshes, a malformed
# file and an open mesh: outputs, reports, logs, the summary (CSV and JSON) with the failures'
# reasons, exit 1, --check on the outputs, a rerun without --overwrite keeping every output,
# usage errors; and SIGTERM once a file's progress shows it past the check: the batch dies by
# the signal, stops its child and leaves nothing partial, and a rerun does the rest.
add_test(NAME meshfix_vol_cli_batch
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/batch_cli.py folder $<TARGET_FILE:meshfix-vol> ${_mf_data}/batch)
add_test(NAME meshfix_vol_cli_batch_sigterm
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/batch_cli.py sigterm $<TARGET_FILE:meshfix-vol>
          ${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj ${_mf_data}/batch_sigterm)
set_tests_properties(meshfix_vol_cli_batch PROPERTIES LABELS meshfix_vol TIMEOUT 600
  PASS_REGULAR_EXPRESSION "batch-folder-ok")
set_tests_properties(meshfix_vol_cli_batch_sigterm PROPERTIES LABELS meshfix_vol TIMEOUT 600
  PASS_REGULAR_EXPRESSION "batch-sigterm-ok")
# A file's run killed by SIGSEGV mid-run (a TetGen crash) fails alone: the other file runs, the row
# says crashed (SIGSEGV), and with --overwrite the crashed file's earlier output and report go.
add_test(NAME meshfix_vol_cli_batch_crash
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/batch_cli.py crash $<TARGET_FILE:meshfix-vol>
          ${CMAKE_CURRENT_SOURCE_DIR}/../data/meshes/coil_small.obj ${_mf_data}/batch_crash)
set_tests_properties(meshfix_vol_cli_batch_crash PROPERTIES LABELS meshfix_vol TIMEOUT 600
  PASS_REGULAR_EXPRESSION "batch-crash-ok")

# CGAL's corner_poly as shipped: an L-shaped prism with concave hexagons. Fanned, the hexagons
# made 12 intersecting pairs and Ω stalled at s = 0.93; ear-clipped (triangulate_polygon.h) it is
# a plain solid: VALID without any flow.
add_test(NAME meshfix_vol_cli_concave_polygons
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol> -DIN=${_mf_pkg}/data/meshes/corner_poly.off
          -DOUT=${_mf_data}/corner_poly.mesh -DREPORT=${_mf_data}/corner_poly.json -DEXPECT=valid
          -DEXPECT_PAIRS=0 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.cmake)
set_tests_properties(meshfix_vol_cli_concave_polygons PROPERTIES LABELS meshfix_vol)

# A self-intersecting component (the coiled capsule) with another set through it (meshfix-vol-
# repair-cases' coil_eye.off): only the coil goes through the flows, the small capsule stays at
# the input and is tetrahedralized on its own; end to end VALID.
add_test(NAME meshfix_vol_cli_components_partly
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol> -DIN=${_mf_data}/coil_eye.off
          -DOUT=${_mf_data}/coil_eye.mesh -DREPORT=${_mf_data}/coil_eye.json -DEXPECT=valid
          "-DEXPECT_MESSAGE=1 of 2 components intersect themselves and went through the flows"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.cmake)
set_tests_properties(meshfix_vol_cli_components_partly PROPERTIES FIXTURES_REQUIRED meshfix_vol_repair_inputs
  LABELS meshfix_vol)

# assimp's spider (assimp-testmodels, installed by scripts/install-deps.sh): repaired (welded,
# degenerate faces dropped, faces flipped back, 6 holes filled), 18 closed components that
# intersect only each other (401 pairs: its eyes, 1/800 of the area, are set into the head). cMCF
# shrank the eyes to points in its first steps (a singular system, a Φ failure); now every
# component is tetrahedralized on its own, without a flow, and the result is VALID.
set(_mf_spider /usr/share/assimp/models/OBJ/spider.obj)
if(EXISTS ${_mf_spider})
  add_test(NAME meshfix_vol_cli_repair_spider
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:meshfix-vol> -DIN=${_mf_spider}
            -DOUT=${_mf_data}/repair_spider.mesh -DEXPECT=valid
            "-DEXPECT_MESSAGE=has zero area (its corners are exactly collinear)" -DEXPECT_APART=18
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_repair.cmake)
  set_tests_properties(meshfix_vol_cli_repair_spider PROPERTIES LABELS meshfix_vol)
endif()
