// Small meshes shared by the meshfix_vol suites.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace meshfix_vol_test {

// Torus (genus 1) with major radius R, minor radius r, outward oriented.
inline void torus(double R, double r, int nu, int nv, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  const double pi = 3.14159265358979323846;
  V.resize(nu * nv, 3);
  F.resize(2 * nu * nv, 3);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
      V.row(i * nv + j) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v);
    }
  int f = 0;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv,
                d = i * nv + (j + 1) % nv;
      F.row(f++) << a, b, c;
      F.row(f++) << a, c, d;
    }
}

// Regular octahedron (closed, genus 0, 8 faces), outward oriented, scaled by s, shifted by t.
inline void octahedron(double s, const Eigen::RowVector3d& t, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  V.resize(6, 3);
  V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  V = (V * s).rowwise() + t;
  F.resize(8, 3);
  F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
}

}  // namespace meshfix_vol_test
