// qiwarp::meshfix_vol from the installed package (Eigen, CGAL and TetGen found by its config):
// the coiled capsule of meshfix_vol's shapes is one closed component that passes the input check.
#include <cstdio>

#include <Eigen/Core>

#include "meshfix_vol/check_input.h"
#include "meshfix_vol/shapes.h"

int main() {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  meshfix_vol::coiled_capsule(1.0, 0.3, 1.0, 1.0, 24, 12, V, F);
  const meshfix_vol::InputReport r = meshfix_vol::check_input(V, F);
  if (r.components != 1 || r.faces != int(F.rows()) || r.min_winding != 0) {
    std::fprintf(stderr, "mesh_consumer: FAILED: %d components, %d faces, min winding %d\n", r.components,
                 r.faces, r.min_winding);
    return 1;
  }
  std::printf("mesh_consumer: OK (%d faces, genus %d)\n", r.faces, r.genus.empty() ? -1 : r.genus[0]);
  return 0;
}
