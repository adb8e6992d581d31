// fuzz_gmsh: Gmsh .msh ASCII 2.2 and 4.1, through the tet-mesh reader of meshfix-check and
// meshfix-vol --check (meshfix_vol_map::read_tet_mesh_text, behind read_tet_mesh). Checks:
// tests/fuzz/mesh_fuzz.h.
#include "mesh_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mesh_fuzz::tet_reader("fuzz.msh", data, size);
  return 0;
}
