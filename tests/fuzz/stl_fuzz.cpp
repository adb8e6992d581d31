// fuzz_stl: STL, ASCII and binary (binary when the size is 84 + 50 n), through both readers that
// take it from outside: meshfix-vol's (meshfix_vol::read_mesh_data, behind read_mesh) and
// meshfix-check's (read_surface_mesh_text, behind read_surface_mesh). Checks:
// tests/fuzz/mesh_fuzz.h; besides, a binary STL that both accept must give both the same mesh
// (its format leaves nothing to interpret: both weld corners with bit-identical coordinates, +0
// and -0 as one, numbered in order of first appearance; NaN corners too, which meshfix-vol's
// welding by double comparison once merged into other vertices).
#include <cstring>

#include "mesh_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mesh_fuzz::surface_readers("fuzz.stl", data, size);
  uint32_t n = 0;
  if (size < 84) return 0;
  std::memcpy(&n, data + 80, 4);
  if (size != 84 + 50ull * n) return 0;
  const std::string bytes = mesh_fuzz::bytes_of(data, size);
  Eigen::MatrixXd V1, V2;
  Eigen::MatrixXi F1, F2;
  std::string error;
  try {
    meshfix_vol::read_mesh_data("fuzz.stl", bytes, V1, F1, mesh_fuzz::kMaxElements);
  } catch (const meshfix_vol::MeshIoError&) {
    return 0;
  }
  if (!meshfix_vol_map::read_surface_mesh_text("fuzz.stl", bytes, V2, F2, error, mesh_fuzz::kMaxElements))
    return 0;
  FUZZ_CHECK(V1.rows() == V2.rows() && F1.rows() == F2.rows());
  FUZZ_CHECK(F1 == F2);
  FUZZ_CHECK(std::memcmp(V1.data(), V2.data(), sizeof(double) * V1.size()) == 0);
  return 0;
}
