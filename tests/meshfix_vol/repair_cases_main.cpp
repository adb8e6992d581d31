// Test-only helper: writes the --repair test inputs (repair_cases.h) as files for the CLI tests:
//   meshfix-vol-repair-cases DIR  ->  DIR/fold.off (a spike 0.3 mean edges through the opposite
//   sheet), DIR/deep_fold.off (3 mean edges through), DIR/torus_fold.off (genus 1: the same spike
//   through a flattened torus), DIR/hole.off, DIR/soup.stl, DIR/sphere.off
//   (nothing to repair), DIR/inside_out.off (that sphere with every face flipped), DIR/coil_eye.off
//   (the coiled capsule, whose ends pass through its coil, with a small capsule set through its
//   tube: one component intersects itself, the other only it).
#include <cstdio>
#include <exception>
#include <string>

#include "meshfix_vol/mesh_io.h"
#include "meshfix_vol/shapes.h"
#include "repair_cases.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: meshfix-vol-repair-cases DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  try {
    Eigen::MatrixXd V;
    Eigen::MatrixXi F;
    meshfix_vol_test::poked_pancake(0.3, V, F);
    meshfix_vol::write_mesh(dir + "/fold.off", V, F);
    meshfix_vol_test::poked_pancake(3.0, V, F);
    meshfix_vol::write_mesh(dir + "/deep_fold.off", V, F);
    meshfix_vol_test::poked_torus(0.3, V, F);
    meshfix_vol::write_mesh(dir + "/torus_fold.off", V, F);
    meshfix_vol_test::holed_sphere(V, F);
    meshfix_vol::write_mesh(dir + "/hole.off", V, F);
    meshfix_vol::pulled_through_sphere(0.0, 10, 12, V, F);
    meshfix_vol::write_mesh(dir + "/sphere.off", V, F);
    Eigen::MatrixXi G = F;
    G.col(1).swap(G.col(2));
    meshfix_vol::write_mesh(dir + "/inside_out.off", V, G);
    if (!meshfix_vol_test::write_jittered_stl(dir + "/soup.stl", V, F, 1e-6)) throw std::runtime_error("cannot write soup.stl");
    Eigen::MatrixXd E;
    Eigen::MatrixXi EF;
    meshfix_vol::coiled_capsule(1.0, 0.3, 1.25, 0.35, 150, 10, V, F);
    meshfix_vol::tube_mesh([](double s) { return Eigen::Vector3d(0.5 + s, -0.1, 0.0); }, 0.12, 8, 10, 3, E, EF);
    const Eigen::Index nv = V.rows(), nf = F.rows();
    V.conservativeResize(nv + E.rows(), 3);
    V.bottomRows(E.rows()) = E;
    F.conservativeResize(nf + EF.rows(), 3);
    F.bottomRows(EF.rows()) = EF.array() + static_cast<int>(nv);
    meshfix_vol::write_mesh(dir + "/coil_eye.off", V, F);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshfix-vol-repair-cases: %s\n", e.what());
    return 1;
  }
  return 0;
}
