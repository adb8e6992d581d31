// meshfix-vol-decimate IN OUT FACES: the test suite's decimation (decimate.h) as a tool, so that
// the decimated inputs of the tests can be run through meshfix-vol by hand (test-only helper).
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "decimate.h"
#include "meshfix_vol/mesh_io.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: meshfix-vol-decimate IN OUT FACES\n");
    return 2;
  }
  try {
    Eigen::MatrixXd V0, V;
    Eigen::MatrixXi F0, F;
    meshfix_vol::read_mesh(argv[1], V0, F0);
    meshfix_vol_test::decimate(V0, F0, std::atoi(argv[3]), V, F);
    meshfix_vol::write_mesh(argv[2], V, F);
    std::fprintf(stderr, "%ld faces, %ld vertices\n", long(F.rows()), long(V.rows()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshfix-vol-decimate: %s\n", e.what());
    return 1;
  }
  return 0;
}
