#include "meshfix_vol_map/bent_bar.h"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace meshfix_vol_map {

BarSurface make_bar_surface(double length, double width, int along, int across) {
  if (along < 1 || across < 2 || across % 2) throw std::invalid_argument("make_bar_surface: bad resolution");
  BarSurface bar;
  std::map<std::tuple<int, int, int>, int> index;
  std::vector<Eigen::Vector3d> pts;
  auto vertex = [&](int i, int j, int k) {
    auto [it, fresh] = index.emplace(std::make_tuple(i, j, k), static_cast<int>(pts.size()));
    if (fresh)
      pts.emplace_back(length * i / along, width * (j / double(across) - 0.5),
                       width * (k / double(across) - 0.5));
    return it->second;
  };
  std::vector<Eigen::Vector3i> tris;
  // Each side: fixed axis value, two running axes; orientation fixed up by the outward normal.
  const int res[3] = {along, across, across};
  for (int axis = 0; axis < 3; ++axis)
    for (int value : {0, res[axis]}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Eigen::Vector3d outward = Eigen::Vector3d::Zero();
      outward(axis) = value ? 1 : -1;
      for (int a = 0; a < res[u]; ++a)
        for (int b = 0; b < res[v]; ++b) {
          int q[4];
          const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
          for (int c = 0; c < 4; ++c) {
            int ijk[3];
            ijk[axis] = value;
            ijk[u] = a + du[c];
            ijk[v] = b + dv[c];
            q[c] = vertex(ijk[0], ijk[1], ijk[2]);
          }
          // alternate diagonals for a symmetric tessellation
          const bool flip = (a + b) % 2;
          Eigen::Vector3i t1 = flip ? Eigen::Vector3i(q[0], q[1], q[3]) : Eigen::Vector3i(q[0], q[1], q[2]);
          Eigen::Vector3i t2 = flip ? Eigen::Vector3i(q[1], q[2], q[3]) : Eigen::Vector3i(q[0], q[2], q[3]);
          for (Eigen::Vector3i t : {t1, t2}) {
            const Eigen::Vector3d nrm = (pts[t(1)] - pts[t(0)]).cross(pts[t(2)] - pts[t(0)]);
            if (nrm.dot(outward) < 0) std::swap(t(1), t(2));
            tris.push_back(t);
          }
        }
    }
  bar.P.resize(pts.size(), 3);
  for (size_t i = 0; i < pts.size(); ++i) bar.P.row(i) = pts[i].transpose();
  bar.F.resize(tris.size(), 3);
  for (size_t i = 0; i < tris.size(); ++i) bar.F.row(i) = tris[i].transpose();
  bar.cap_start_center = index.at({0, across / 2, across / 2});
  bar.cap_end_center = index.at({along, across / 2, across / 2});
  return bar;
}

Eigen::MatrixXd bend_bar(const Eigen::MatrixXd& P, double radius, double pitch) {
  Eigen::MatrixXd B(P.rows(), 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const double phi = P(i, 0) / radius, r = radius - P(i, 1);
    B(i, 0) = r * std::cos(phi);
    B(i, 1) = r * std::sin(phi);
    B(i, 2) = P(i, 2) + pitch * phi / (2 * M_PI);
  }
  return B;
}

}  // namespace meshfix_vol_map
