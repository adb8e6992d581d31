// Test-only shortest-edge-collapse decimation (thesis Fig. 5.12: decimation creates
// self-intersections). Each collapse moves the edge's endpoints to its midpoint if the link
// condition holds and no remaining face turns by more than ~70 degrees; vertices keep their
// relative order. Naive O(F) search per collapse: fine for the few-thousand-face test inputs.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <set>
#include <vector>

namespace meshfix_vol_test {

inline void decimate(const Eigen::MatrixXd& V0, const Eigen::MatrixXi& F0, int target_faces, Eigen::MatrixXd& V,
                     Eigen::MatrixXi& F) {
  Eigen::MatrixXd P = V0;
  std::vector<Eigen::Vector3i> faces;
  for (Eigen::Index f = 0; f < F0.rows(); ++f) faces.emplace_back(F0(f, 0), F0(f, 1), F0(f, 2));
  std::vector<char> face_alive(faces.size(), 1);
  std::vector<std::vector<int>> vf(static_cast<size_t>(P.rows()));
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) vf[static_cast<size_t>(faces[f][k])].push_back(static_cast<int>(f));
  auto normal = [&](const Eigen::Vector3i& t, const Eigen::MatrixXd& X) {
    const Eigen::Vector3d a = X.row(t[0]).transpose(), b = X.row(t[1]).transpose(), c = X.row(t[2]).transpose();
    return Eigen::Vector3d((b - a).cross(c - a));
  };
  std::set<std::pair<int, int>> rejected;
  int alive = static_cast<int>(faces.size());
  while (alive > target_faces) {
    double best = std::numeric_limits<double>::infinity();
    int bu = -1, bv = -1;
    for (size_t f = 0; f < faces.size(); ++f) {
      if (!face_alive[f]) continue;
      for (int k = 0; k < 3; ++k) {
        const int u = std::min(faces[f][k], faces[f][(k + 1) % 3]), v = std::max(faces[f][k], faces[f][(k + 1) % 3]);
        const double len = (P.row(u) - P.row(v)).squaredNorm();
        if (len < best && !rejected.count({u, v})) best = len, bu = u, bv = v;
      }
    }
    if (bu < 0) break;
    // Link condition: the endpoints' common neighbours are exactly the two opposite corners.
    std::set<int> nu, nv;
    for (int f : vf[static_cast<size_t>(bu)])
      for (int k = 0; k < 3; ++k) nu.insert(faces[static_cast<size_t>(f)][k]);
    for (int f : vf[static_cast<size_t>(bv)])
      for (int k = 0; k < 3; ++k) nv.insert(faces[static_cast<size_t>(f)][k]);
    int common = 0;
    for (int x : nu) common += x != bu && x != bv && nv.count(x);
    Eigen::MatrixXd Q = P;
    Q.row(bu) = Q.row(bv) = 0.5 * (P.row(bu) + P.row(bv));
    bool ok = common == 2;
    for (int f : vf[static_cast<size_t>(bv)]) {
      if (!ok) break;
      Eigen::Vector3i t = faces[static_cast<size_t>(f)];
      if ((t.array() == bu).any()) continue;  // removed
      const Eigen::Vector3d n0 = normal(t, P);
      for (int k = 0; k < 3; ++k)
        if (t[k] == bv) t[k] = bu;
      const Eigen::Vector3d n1 = normal(t, Q);
      ok = n1.norm() > 0 && n0.dot(n1) > 0.35 * n0.norm() * n1.norm();
    }
    for (int f : vf[static_cast<size_t>(bu)]) {
      if (!ok) break;
      const Eigen::Vector3i& t = faces[static_cast<size_t>(f)];
      if ((t.array() == bv).any()) continue;
      const Eigen::Vector3d n0 = normal(t, P), n1 = normal(t, Q);
      ok = n1.norm() > 0 && n0.dot(n1) > 0.35 * n0.norm() * n1.norm();
    }
    if (!ok) {
      rejected.insert({bu, bv});
      continue;
    }
    P = Q;
    std::vector<int> keep;
    for (int f : vf[static_cast<size_t>(bu)]) {
      if ((faces[static_cast<size_t>(f)].array() == bv).any()) {
        face_alive[static_cast<size_t>(f)] = 0;
        --alive;
      } else {
        keep.push_back(f);
      }
    }
    for (int f : vf[static_cast<size_t>(bv)]) {
      if (!face_alive[static_cast<size_t>(f)]) continue;
      Eigen::Vector3i& t = faces[static_cast<size_t>(f)];
      for (int k = 0; k < 3; ++k)
        if (t[k] == bv) t[k] = bu;
      keep.push_back(f);
    }
    vf[static_cast<size_t>(bu)] = keep;
    vf[static_cast<size_t>(bv)].clear();
    // Every other vertex's face list may hold the removed faces: drop them lazily.
    for (auto& list : vf)
      list.erase(std::remove_if(list.begin(), list.end(), [&](int f) { return !face_alive[static_cast<size_t>(f)]; }),
                 list.end());
    rejected.clear();
  }
  // Compact, keeping the surviving vertices in their original order.
  std::vector<int> remap(static_cast<size_t>(P.rows()), -1);
  int n = 0;
  for (size_t f = 0; f < faces.size(); ++f)
    if (face_alive[f])
      for (int k = 0; k < 3; ++k) remap[static_cast<size_t>(faces[f][k])] = 0;
  for (auto& r : remap)
    if (r == 0) r = n++;
  V.resize(n, 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (remap[static_cast<size_t>(i)] >= 0) V.row(remap[static_cast<size_t>(i)]) = P.row(i);
  F.resize(alive, 3);
  int row = 0;
  for (size_t f = 0; f < faces.size(); ++f)
    if (face_alive[f]) F.row(row++) << remap[static_cast<size_t>(faces[f][0])], remap[static_cast<size_t>(faces[f][1])],
                            remap[static_cast<size_t>(faces[f][2])];
}

}  // namespace meshfix_vol_test
