# Mesh fuzz targets (included by tests/fuzz/CMakeLists.txt; docs/fuzzing.md, "Mesh and tet-mesh
# parsers"): the surface formats through meshfix-vol's and meshfix-check's readers, the tet-mesh
# formats through the reader of meshfix-check / meshfix-vol --check. The replay also runs the
# matching models of Debian's assimp-testmodels (real and malformed), when installed.
if(QIWARP_BUILD_MESH)
  set(_assimp /usr/share/assimp/models)
  set(_mesh_libs meshfix_vol meshfix_vol_map)
  qiwarp_add_fuzz_target(off SOURCES off_fuzz.cpp LIBS ${_mesh_libs}
    CORPUS_EXTRA ${_assimp}/OFF ${_assimp}/invalid/OutOfMemory.off ${_assimp}/invalid/empty.off)
  qiwarp_add_fuzz_target(obj SOURCES obj_fuzz.cpp LIBS ${_mesh_libs}
    CORPUS_EXTRA ${_assimp}/OBJ ${_assimp}/invalid/empty.obj ${_assimp}/invalid/malformed.obj
                 ${_assimp}/invalid/malformed2.obj)
  qiwarp_add_fuzz_target(ply SOURCES ply_fuzz.cpp LIBS ${_mesh_libs}
    CORPUS_EXTRA ${_assimp}/PLY ${_assimp}/invalid/empty.ply)
  qiwarp_add_fuzz_target(stl SOURCES stl_fuzz.cpp LIBS ${_mesh_libs} CORPUS_EXTRA ${_assimp}/STL)
  foreach(_tet medit gmsh vtk tetgen)
    qiwarp_add_fuzz_target(${_tet} SOURCES ${_tet}_fuzz.cpp LIBS ${_mesh_libs})
  endforeach()
endif()
