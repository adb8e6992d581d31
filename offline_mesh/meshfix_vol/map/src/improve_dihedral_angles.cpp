#include "meshfix_vol_map/improve_dihedral_angles.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "meshfix_vol_map/exact_orientation.h"

namespace meshfix_vol_map {

double tet_min_dihedral_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                            const Eigen::Vector3d& d) {
  const Eigen::Vector3d p[4] = {a, b, c, d};
  // Outward face normals n_k (face opposite vertex k); the dihedral angle at the edge shared by
  // faces i and j is pi minus the angle between n_i and n_j.
  Eigen::Vector3d nrm[4];
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d& q0 = p[(k + 1) % 4];
    const Eigen::Vector3d& q1 = p[(k + 2) % 4];
    const Eigen::Vector3d& q2 = p[(k + 3) % 4];
    Eigen::Vector3d nk = (q1 - q0).cross(q2 - q0);
    if (nk.dot(p[k] - q0) > 0) nk = -nk;
    const double len = nk.norm();
    if (!(len > 0)) return 0;
    nrm[k] = nk / len;
  }
  double worst = 180;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double cosang = std::clamp(-nrm[i].dot(nrm[j]), -1.0, 1.0);
      worst = std::min(worst, std::acos(cosang) * 180 / M_PI);
    }
  return worst;
}

namespace {

using Eigen::Index;
using Eigen::Vector3d;

double star_quality(const Eigen::MatrixXd& V, const Eigen::MatrixXi& T, const std::vector<int>& star, int v,
                    const Vector3d& at, bool exact) {
  double q = 180;
  for (int t : star) {
    Vector3d p[4];
    for (int k = 0; k < 4; ++k) p[k] = T(t, k) == v ? at : Vector3d(V.row(T(t, k)).transpose());
    const Vector3d e1 = p[1] - p[0], e2 = p[2] - p[0], e3 = p[3] - p[0];
    if (!(e1.dot(e2.cross(e3)) > 0)) return -1;
    if (exact && orient3d_exact(p[0], p[1], p[2], p[3]) <= 0) return -1;
    q = std::min(q, tet_min_dihedral_deg(p[0], p[1], p[2], p[3]));
  }
  return q;
}

}  // namespace

ImproveDihedralStats improve_dihedral_angles(Eigen::MatrixXd& V, const Eigen::MatrixXi& T, int n_fixed,
                                             const ImproveDihedralOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  ImproveDihedralStats st;
  const Index nt = T.rows();
  std::vector<double> q(static_cast<size_t>(nt));
  auto tet_q = [&](Index t) {
    return tet_min_dihedral_deg(V.row(T(t, 0)), V.row(T(t, 1)), V.row(T(t, 2)), V.row(T(t, 3)));
  };
  for (Index t = 0; t < nt; ++t) q[static_cast<size_t>(t)] = tet_q(t);
  st.min_before_deg = nt ? *std::min_element(q.begin(), q.end()) : 0;
  std::vector<std::vector<int>> stars(static_cast<size_t>(V.rows()));
  for (Index t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k) stars[static_cast<size_t>(T(t, k))].push_back(static_cast<int>(t));
  // First `sweeps` passes over every tet below the target, then up to 4x as many focused on the
  // tets near the current smallest angle (cheap passes that keep raising the minimum).
  // The focused passes stop when the smallest angle has not grown by 0.01 deg in 3 of them.
  std::vector<double> minima;
  for (int sweep = 0; sweep < 5 * opt.sweeps && elapsed() < opt.max_seconds; ++sweep) {
    const double current = *std::min_element(q.begin(), q.end());
    if (sweep >= opt.sweeps) {
      if (minima.size() >= 3 && current < minima[minima.size() - 3] + 0.01) break;
      minima.push_back(current);
    }
    ++st.sweeps;
    const double threshold = sweep < opt.sweeps ? opt.target_deg : std::min(opt.target_deg, 1.5 * current + 1);
    // Free vertices of bad tets, the worst tets' vertices first.
    std::vector<std::pair<double, int>> todo;
    for (Index t = 0; t < nt; ++t)
      if (q[static_cast<size_t>(t)] < threshold)
        for (int k = 0; k < 4; ++k)
          if (T(t, k) >= n_fixed) todo.push_back({q[static_cast<size_t>(t)], T(t, k)});
    std::sort(todo.begin(), todo.end());
    std::vector<char> seen(static_cast<size_t>(V.rows()), 0);
    long long moved = 0;
    for (const auto& item : todo) {
      const int v = item.second;
      if (seen[static_cast<size_t>(v)]) continue;
      seen[static_cast<size_t>(v)] = 1;
      const std::vector<int>& star = stars[static_cast<size_t>(v)];
      const Vector3d p = V.row(v).transpose();
      double best = star_quality(V, T, star, v, p, false);
      Vector3d best_at = p;
      // Scale: the shortest edge at v.
      double h = INFINITY;
      Vector3d centroid = Vector3d::Zero();
      int count = 0;
      for (int t : star)
        for (int k = 0; k < 4; ++k)
          if (T(t, k) != v) {
            const Vector3d w = V.row(T(t, k)).transpose();
            h = std::min(h, (w - p).norm());
            centroid += w;
            ++count;
          }
      centroid /= count;
      std::vector<Vector3d> cand;
      for (double lambda : {1.0, 0.5, 0.25, 0.1}) cand.push_back(p + lambda * (centroid - p));
      // Direction that opens the worst angle of the star: finite-difference gradient of the
      // star's smallest angle (a subgradient of the max-min problem).
      const double fd = 1e-4 * h;
      Vector3d g;
      for (int c = 0; c < 3; ++c) {
        Vector3d x = p;
        x(c) += fd;
        const double qp = star_quality(V, T, star, v, x, false);
        x(c) -= 2 * fd;
        const double qm = star_quality(V, T, star, v, x, false);
        g(c) = qp < 0 || qm < 0 ? 0 : (qp - qm) / (2 * fd);
      }
      if (g.norm() > 0)
        for (double a : {0.3, 0.1, 0.03, 0.01}) cand.push_back(p + a * h * g.normalized());
      for (const Vector3d& x : cand) {
        const double qx = star_quality(V, T, star, v, x, false);
        if (qx > best) best = qx, best_at = x;
      }
      if (best_at == p) continue;
      // Accept only when exact orientation agrees (the float test above is a filter).
      if (star_quality(V, T, star, v, best_at, true) < 0) continue;
      V.row(v) = best_at.transpose();
      for (int t : star) q[static_cast<size_t>(t)] = tet_q(t);
      ++moved;
    }
    st.moves += moved;
    if (!moved && sweep >= opt.sweeps) break;
    if (!moved) sweep = opt.sweeps - 1;  // the broad passes are done: focus
  }
  st.min_after_deg = nt ? *std::min_element(q.begin(), q.end()) : 0;
  st.seconds = elapsed();
  return st;
}

}  // namespace meshfix_vol_map
