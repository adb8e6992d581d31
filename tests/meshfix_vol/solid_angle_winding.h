// Test-only, independent of the library's exact ray-casting winding number: the generalized
// winding number of a closed triangle mesh at p as the sum of the triangles' solid angles seen
// from p (Van Oosterom and Strackee 1983) over 4π, in float64. Integral away from the surface.
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace meshfix_vol_test {

inline double solid_angle_winding(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::Vector3d& p) {
  double w = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose() - p, b = V.row(F(f, 1)).transpose() - p,
                          c = V.row(F(f, 2)).transpose() - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    w += 2 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
  }
  return w / (4 * M_PI);
}

}  // namespace meshfix_vol_test
