// fuzz_tetgen: TetGen's .node + .ele pair, through the tet-mesh reader of meshfix-check and
// meshfix-vol --check (meshfix_vol_map::read_tetgen_text, which read_tet_mesh calls with the two
// files beside the name it is given). One input holds both files: the .node text, a NUL byte (no
// TetGen text file holds one), the .ele text; without a NUL the whole input is the .node and the
// .ele is empty. Checks: tests/fuzz/mesh_fuzz.h.
#include "mesh_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = mesh_fuzz::bytes_of(data, size);
  const size_t nul = bytes.find('\0');
  const std::string node = bytes.substr(0, nul);
  const std::string ele = nul == std::string::npos ? std::string() : bytes.substr(nul + 1);
  Eigen::MatrixXd TV;
  Eigen::MatrixXi T;
  std::string error;
  if (meshfix_vol_map::read_tetgen_text("fuzz.node", node, "fuzz.ele", ele, TV, T, error,
                                        mesh_fuzz::kMaxElements))
    mesh_fuzz::check_mesh(TV, T, 4, false);
  else
    FUZZ_CHECK(error.compare(0, 5, "fuzz.") == 0);  // names the .node or the .ele
  return 0;
}
