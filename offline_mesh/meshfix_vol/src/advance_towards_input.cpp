#include "meshfix_vol/advance_towards_input.h"

#include <Eigen/Geometry>  // cross
#include <algorithm>
#include <vector>

#include "vertex_rings.h"

namespace meshfix_vol {

namespace {

Eigen::Vector3d face_normal(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int f) {
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return (b - a).cross(c - a);  // twice the area, along the normal
}

}  // namespace

Eigen::VectorXd advance_weights(const Eigen::MatrixXi& F, Eigen::Index n, const std::vector<std::pair<int, int>>& pairs,
                                int inner, int outer) {
  std::vector<int> hops(static_cast<size_t>(n), -1);
  const auto nbrs = detail::vertex_neighbours(F, n);
  std::vector<int> queue;
  for (const auto& [a, b] : pairs)
    for (int f : {a, b})
      for (int k = 0; k < 3; ++k)
        if (hops[static_cast<size_t>(F(f, k))] < 0) hops[static_cast<size_t>(F(f, k))] = 0, queue.push_back(F(f, k));
  for (size_t i = 0; i < queue.size(); ++i)
    for (int w : nbrs[static_cast<size_t>(queue[i])])
      if (hops[static_cast<size_t>(w)] < 0) hops[static_cast<size_t>(w)] = hops[static_cast<size_t>(queue[i])] + 1, queue.push_back(w);
  Eigen::VectorXd W(n);
  for (Eigen::Index v = 0; v < n; ++v) {
    const int h = hops[static_cast<size_t>(v)];
    W(v) = h < 0 ? 1.0 : std::clamp(double(h - inner) / double(std::max(1, outer - inner)), 0.0, 1.0);
  }
  return W;
}

AdvanceResult advance_towards_input(const Eigen::MatrixXd& U0, const Eigen::MatrixXd& V0, const Eigen::MatrixXi& F,
                                    const SelfIntersections& detector, const Eigen::VectorXd& W,
                                    const AdvanceOptions& options) {
  Eigen::MatrixXd D = V0 - U0;
  if (W.size() == D.rows()) D = W.asDiagonal() * D;
  std::vector<Eigen::Vector3d> nu(F.rows());
  std::vector<double> av(F.rows());
  for (int f = 0; f < F.rows(); ++f) nu[f] = face_normal(U0, F, f), av[f] = face_normal(V0, F, f).norm();
  // Separation below the margin that U_0 itself has is allowed (Ψ may end with near pairs).
  auto separation = [&](const Eigen::MatrixXd& B) {
    double d = options.margin;
    if (options.margin > 0)
      for (const NearPair& p : detector.near_pairs(B, options.margin)) d = std::min(d, p.distance);
    return d;
  };
  const double min_separation = separation(U0);
  AdvanceResult r;
  auto acceptable = [&](double s, Eigen::MatrixXd& B) {
    ++r.tests;
    B = U0 + s * D;
    for (int f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3d n = face_normal(B, F, f);
      const double area = n.norm(), floor = options.min_area_ratio * std::min(nu[f].norm(), av[f]);
      if (!(area >= floor) || n.dot(nu[f]) <= 0) return false;
    }
    return !detector.any(B) && separation(B) >= options.min_separation_ratio * min_separation;
  };
  r.U = U0;
  double lo = 0, hi = 1;
  Eigen::MatrixXd B;
  if (acceptable(1.0, B)) {
    r.s = 1;
    r.U = B;
    return r;
  }
  for (int k = 0; k < options.bisection_steps; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (acceptable(mid, B)) {
      lo = mid;
      r.U = B;
    } else {
      hi = mid;
    }
  }
  r.s = lo;
  return r;
}

}  // namespace meshfix_vol
