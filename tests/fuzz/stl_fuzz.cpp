// fuzz_stl: STL: ASCII and binary (binary when the size is 84 + 50 n), through both readers that
// take it from outside: meshfix-vol's (meshfix_vol::read_mesh_data, behind read_mesh) and meshfix-
// check's (read_surface_mesh_text, behind read_surface_mesh). Checks: tests/fuzz/mesh_fuzz.h.
#include "mesh_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mesh_fuzz::surface_readers("fuzz.stl", data, size);
  return 0;
}
