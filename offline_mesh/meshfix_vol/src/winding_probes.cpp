#include "meshfix_vol/winding_probes.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace meshfix_vol {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d corners(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int f) {
  Matrix3d T;
  for (int k = 0; k < 3; ++k) T.row(k) = V.row(F(f, k));
  return T;
}

Vector3d unit_normal(const Matrix3d& T) {
  return (T.row(1) - T.row(0)).cross(T.row(2) - T.row(0)).transpose().normalized();
}

// The points where triangle T meets the plane (a, n), as an interval along direction D:
// returns false if T does not reach the plane. lo/hi: the extreme points.
bool plane_crossing(const Matrix3d& T, const Vector3d& a, const Vector3d& n, const Vector3d& D,
                    Vector3d& lo, Vector3d& hi) {
  double d[3];
  for (int k = 0; k < 3; ++k) d[k] = n.dot(T.row(k).transpose() - a);
  std::vector<Vector3d> pts;
  for (int k = 0; k < 3; ++k) {
    const int j = (k + 1) % 3;
    if (d[k] == 0) pts.push_back(T.row(k).transpose());
    if ((d[k] < 0 && d[j] > 0) || (d[k] > 0 && d[j] < 0))
      pts.push_back(T.row(k).transpose() + (T.row(j) - T.row(k)).transpose() * (d[k] / (d[k] - d[j])));
  }
  if (pts.empty()) return false;
  lo = hi = pts[0];
  for (const Vector3d& p : pts) {
    if (D.dot(p) < D.dot(lo)) lo = p;
    if (D.dot(p) > D.dot(hi)) hi = p;
  }
  return true;
}

// Segment where triangles A and B cross (floating point; the pair is known to intersect).
// False for coplanar pairs (no single segment).
bool crossing_segment(const Matrix3d& A, const Matrix3d& B, Vector3d& p, Vector3d& q) {
  const Vector3d na = unit_normal(A), nb = unit_normal(B);
  const Vector3d D = na.cross(nb);
  if (D.norm() < 1e-12) return false;
  Vector3d alo, ahi, blo, bhi;
  if (!plane_crossing(A, B.row(0).transpose(), nb, D, alo, ahi)) return false;
  if (!plane_crossing(B, A.row(0).transpose(), na, D, blo, bhi)) return false;
  p = D.dot(alo) > D.dot(blo) ? alo : blo;
  q = D.dot(ahi) < D.dot(bhi) ? ahi : bhi;
  if (D.dot(p) > D.dot(q)) p = q = 0.5 * (p + q);  // rounding of a touching pair
  return true;
}

// Whether x (on T's plane up to rounding) lies in triangle T, with a relative tolerance: a
// point just outside only adds a harmless extra cut.
bool inside(const Matrix3d& T, const Vector3d& n, const Vector3d& x) {
  const double tol = -1e-9 * (T.row(1) - T.row(0)).squaredNorm();
  for (int k = 0; k < 3; ++k) {
    const Vector3d a = T.row(k).transpose(), b = T.row((k + 1) % 3).transpose();
    if (n.dot((b - a).cross(x - a)) < tol) return false;
  }
  return true;
}

}  // namespace

WindingProbes winding_probes(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                             const std::vector<std::pair<int, int>>& pairs) {
  std::vector<Vector3d> pts;
  std::vector<int> face, other;
  auto add = [&](const Vector3d& p, int f, int g = -1) {
    pts.push_back(p);
    face.push_back(f);
    other.push_back(g);
  };
  // A step far below the local size, but far above double rounding at the coordinates.
  auto step = [](double size, const Vector3d& at) { return std::max(size, 1e-9 * (at.norm() + 1)); };
  for (int f = 0; f < F.rows(); ++f) {
    const Matrix3d T = corners(V, F, f);
    const Vector3d n = unit_normal(T), g = T.colwise().mean().transpose();
    const double area = 0.5 * (T.row(1) - T.row(0)).cross(T.row(2) - T.row(0)).norm();
    const double h = step(1e-4 * std::sqrt(area), g);
    add(g + h * n, f);
    add(g - h * n, f);
  }
  std::vector<std::vector<int>> crossing(static_cast<size_t>(F.rows()));
  for (const auto& [a, b] : pairs)
    if (a != b) crossing[static_cast<size_t>(a)].push_back(b), crossing[static_cast<size_t>(b)].push_back(a);
  for (const auto& [a, b] : pairs) {
    if (a == b) continue;  // a zero-area face; check_input rejects those before
    const Matrix3d A = corners(V, F, a), B = corners(V, F, b);
    Vector3d p, q;
    if (!crossing_segment(A, B, p, q)) {
      // Coplanar overlap: a barycentric grid on both faces, both sides.
      for (int f : {a, b}) {
        const Matrix3d T = f == a ? A : B;
        const Vector3d n = unit_normal(T);
        const double size = (T.row(1) - T.row(0)).norm() + (T.row(2) - T.row(0)).norm();
        const int k = 8;
        for (int i = 0; i <= k; ++i)
          for (int j = 0; i + j <= k; ++j) {
            const double u = (i + 1.0 / 3) / (k + 1), v = (j + 1.0 / 3) / (k + 1);
            const Vector3d x = T.row(0).transpose() + u * (T.row(1) - T.row(0)).transpose() +
                               v * (T.row(2) - T.row(0)).transpose();
            const double h = step(1e-6 * size, x);
            add(x + h * n, f, f == a ? b : a);
            add(x - h * n, f, f == a ? b : a);
          }
      }
      continue;
    }
    // Split the segment where third faces crossing a or b cut it (where the sectors change).
    std::vector<double> cut = {0, 1};
    for (int f : {a, b})
      for (int c : crossing[static_cast<size_t>(f)]) {
        if (c == a || c == b) continue;
        const Matrix3d C = corners(V, F, c);
        const Vector3d nc = unit_normal(C);
        const double dp = nc.dot(p - C.row(0).transpose()), dq = nc.dot(q - C.row(0).transpose());
        if (!((dp < 0 && dq > 0) || (dp > 0 && dq < 0))) continue;
        const double t = dp / (dp - dq);
        if (inside(C, nc, p + t * (q - p))) cut.push_back(t);
      }
    std::sort(cut.begin(), cut.end());
    const Vector3d e = q - p;
    const Vector3d na = unit_normal(A), nb = unit_normal(B);
    const Vector3d dir = e.norm() > 0 ? e.normalized() : na.cross(nb).normalized();
    // In-plane directions perpendicular to the segment: the four half-planes around it are
    // ±da (in a) and ±db (in b); the sectors between them are bisected by ±da ± db.
    const Vector3d da = na.cross(dir).normalized(), db = nb.cross(dir).normalized();
    for (size_t i = 0; i + 1 < cut.size(); ++i) {
      const double t0 = cut[i], t1 = cut[i + 1];
      const Vector3d m = p + 0.5 * (t0 + t1) * e;
      // Scale: the piece's length, or the faces' size for a (near) point contact.
      const double len = std::max((t1 - t0) * e.norm(), 1e-3 * (A.row(1) - A.row(0)).norm());
      for (double rel : {1e-3, 1e-6})
        for (int sa : {-1, 1})
          for (int sb : {-1, 1}) {
            const Vector3d bis = (sa * da + sb * db).normalized();
            add(m + step(rel * len, m) * bis, a, b);
          }
    }
  }
  WindingProbes out;
  out.points.resize(static_cast<Eigen::Index>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) out.points.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  out.face = std::move(face);
  out.other = std::move(other);
  return out;
}

}  // namespace meshfix_vol
