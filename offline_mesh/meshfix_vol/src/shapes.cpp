#include <Eigen/Dense>
#include "meshfix_vol/shapes.h"

#include <cmath>
#include <vector>

namespace meshfix_vol {

void tube_mesh(const std::function<Eigen::Vector3d(double)>& centerline, double r, int rings,
               int segments, int cap_rings, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  const double pi = 3.14159265358979323846;
  std::vector<Eigen::Vector3d> c(static_cast<size_t>(rings)), t(static_cast<size_t>(rings));
  for (int i = 0; i < rings; ++i) c[static_cast<size_t>(i)] = centerline(static_cast<double>(i) / (rings - 1));
  for (int i = 0; i < rings; ++i) {
    const int a = std::max(0, i - 1), b = std::min(rings - 1, i + 1);
    t[static_cast<size_t>(i)] = (c[static_cast<size_t>(b)] - c[static_cast<size_t>(a)]).normalized();
  }
  // Parallel transport of a normal along the tangents.
  std::vector<Eigen::Vector3d> n(static_cast<size_t>(rings));
  Eigen::Vector3d seed = std::abs(t[0].x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  n[0] = (seed - seed.dot(t[0]) * t[0]).normalized();
  for (int i = 1; i < rings; ++i) {
    const Eigen::Vector3d& ti = t[static_cast<size_t>(i)];
    Eigen::Vector3d m = n[static_cast<size_t>(i - 1)];
    n[static_cast<size_t>(i)] = (m - m.dot(ti) * ti).normalized();
  }
  std::vector<Eigen::Vector3d> pts;
  auto circle = [&](const Eigen::Vector3d& center, const Eigen::Vector3d& tt, const Eigen::Vector3d& nn, double rad) {
    const Eigen::Vector3d bb = tt.cross(nn);
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * pi * (j + 0.5) / segments;
      pts.push_back(center + rad * (std::cos(phi) * nn + std::sin(phi) * bb));
    }
  };
  // rows of circles: start cap (pole side first), tube, end cap.
  std::vector<int> row_start;
  for (int k = cap_rings; k >= 1; --k) {
    const double a = 0.5 * pi * k / (cap_rings + 1);
    row_start.push_back(static_cast<int>(pts.size()));
    circle(c[0] - r * std::sin(a) * t[0], t[0], n[0], r * std::cos(a));
  }
  for (int i = 0; i < rings; ++i) {
    row_start.push_back(static_cast<int>(pts.size()));
    circle(c[static_cast<size_t>(i)], t[static_cast<size_t>(i)], n[static_cast<size_t>(i)], r);
  }
  const size_t L = static_cast<size_t>(rings - 1);
  for (int k = 1; k <= cap_rings; ++k) {
    const double a = 0.5 * pi * k / (cap_rings + 1);
    row_start.push_back(static_cast<int>(pts.size()));
    circle(c[L] + r * std::sin(a) * t[L], t[L], n[L], r * std::cos(a));
  }
  const int pole0 = static_cast<int>(pts.size());
  pts.push_back(c[0] - r * t[0]);
  const int pole1 = static_cast<int>(pts.size());
  pts.push_back(c[L] + r * t[L]);
  std::vector<Eigen::Vector3i> tris;
  // Circles run counter-clockwise around +t; rows advance along +t. Outward faces:
  for (size_t row = 0; row + 1 < row_start.size(); ++row)
    for (int j = 0; j < segments; ++j) {
      const int a = row_start[row] + j, b = row_start[row] + (j + 1) % segments;
      const int c2 = row_start[row + 1] + j, d = row_start[row + 1] + (j + 1) % segments;
      tris.emplace_back(a, b, d);
      tris.emplace_back(a, d, c2);
    }
  for (int j = 0; j < segments; ++j) {
    const int a = row_start.front() + j, b = row_start.front() + (j + 1) % segments;
    tris.emplace_back(pole0, b, a);
    const int e = row_start.back() + j, f = row_start.back() + (j + 1) % segments;
    tris.emplace_back(pole1, e, f);
  }
  V.resize(static_cast<Eigen::Index>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = tris[i].transpose();
}

void coiled_capsule(double R, double r, double turns, double pitch, int rings, int segments,
                    Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  const double pi = 3.14159265358979323846;
  tube_mesh([&](double s) {
    const double th = 2 * pi * turns * s;
    return Eigen::Vector3d(R * std::cos(th), R * std::sin(th), pitch * turns * s);
  }, r, rings, segments, std::max(2, segments / 4), V, F);
}

void bent_capsule(double R, double r, double angle, int rings, int segments, Eigen::MatrixXd& V,
                  Eigen::MatrixXi& F) {
  // Straight leg, arc, straight leg, each a third of the rings: the caps stay away from the bend.
  const double leg = 4 * r;
  tube_mesh([&](double s) {
    if (s < 1.0 / 3) return Eigen::Vector3d(R, -leg * (1 - 3 * s), 0);
    if (s <= 2.0 / 3) {
      const double th = angle * (3 * s - 1);
      return Eigen::Vector3d(R * std::cos(th), R * std::sin(th), 0);
    }
    const Eigen::Vector3d end(R * std::cos(angle), R * std::sin(angle), 0), t(-std::sin(angle), std::cos(angle), 0);
    return Eigen::Vector3d(end + leg * (3 * s - 2) * t);
  }, r, rings, segments, std::max(2, segments / 4), V, F);
}

}  // namespace meshfix_vol

namespace meshfix_vol {

void pulled_through_sphere(double depth, int latitudes, int segments, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  // A unit sphere made as a capsule with a negligible straight part along z.
  tube_mesh([](double s) { return Eigen::Vector3d(0, 0, -0.01 + 0.02 * s); }, 1.0, 2, segments, latitudes / 2, V, F);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    if (V(i, 2) <= 0) continue;
    const double u = std::max(0.0, 1.0 - V(i, 0) * V(i, 0) - V(i, 1) * V(i, 1));
    V(i, 2) -= depth * u * u;
  }
}

}  // namespace meshfix_vol
