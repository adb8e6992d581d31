// Test-only shortest-edge-collapse decimation (thesis Fig. 5.12: decimation creates
// self-intersections). Each collapse moves the edge's endpoints to its midpoint if the link
// condition holds and no remaining face turns by more than ~70 degrees; vertices keep their
// relative order. One O(F) pass over the edges per collapse: fine for the ~10k-face test inputs.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <set>
#include <vector>

namespace meshfix_vol_test {

inline void decimate(const Eigen::MatrixXd& V0, const Eigen::MatrixXi& F0, int target_faces, Eigen::MatrixXd& V,
                     Eigen::MatrixXi& F) {
  // Positions as plain rows (not MatrixXd blocks) and only the two moved rows tried out per
  // collapse: the same arithmetic in the same order as the first version of this helper (a copy
  // of the whole matrix per trial, every face list swept per collapse), whose output the tests'
  // expectations were measured on, at a cost that lets the sanitizer stage run it (under
  // ASan+UBSan the old one took 178 s for the bull).
  std::vector<Eigen::Vector3d> P(static_cast<size_t>(V0.rows()));
  for (Eigen::Index i = 0; i < V0.rows(); ++i) P[static_cast<size_t>(i)] = V0.row(i).transpose();
  std::vector<Eigen::Vector3i> faces;
  for (Eigen::Index f = 0; f < F0.rows(); ++f) faces.emplace_back(F0(f, 0), F0(f, 1), F0(f, 2));
  std::vector<char> face_alive(faces.size(), 1);
  std::vector<std::vector<int>> vf(P.size());
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) vf[static_cast<size_t>(faces[f][k])].push_back(static_cast<int>(f));
  // The trial positions: every vertex where it is, except mu and mv, both at `mid`.
  int mu = -1, mv = -1;
  Eigen::Vector3d mid;
  auto at = [&](int i, bool trial) -> const Eigen::Vector3d& {
    return trial && (i == mu || i == mv) ? mid : P[static_cast<size_t>(i)];
  };
  auto normal = [&](const Eigen::Vector3i& t, bool trial) {
    const Eigen::Vector3d a = at(t[0], trial), b = at(t[1], trial), c = at(t[2], trial);
    return Eigen::Vector3d((b - a).cross(c - a));
  };
  std::set<std::pair<int, int>> rejected;
  int alive = static_cast<int>(faces.size());
  // The edge tried next is the shortest one not rejected since the last collapse, the first in
  // face order among equal lengths. A rejected trial changes nothing else, so the candidates
  // sorted once per collapse by (squared length, position in face order) serve a whole run of
  // trials; only the shortest `want` are sorted (more when a run rejects all of them).
  struct Candidate {
    double len;
    int pos, u, v;
    bool operator<(const Candidate& o) const { return len < o.len || (len == o.len && pos < o.pos); }
  };
  std::vector<Candidate> candidates;
  size_t sorted = 0, next = 0, want = 0;
  bool stale = true;
  while (alive > target_faces) {
    if (stale) {
      candidates.clear();
      for (size_t f = 0; f < faces.size(); ++f) {
        if (!face_alive[f]) continue;
        for (int k = 0; k < 3; ++k) {
          const int u = std::min(faces[f][k], faces[f][(k + 1) % 3]), v = std::max(faces[f][k], faces[f][(k + 1) % 3]);
          const Eigen::Vector3d& pu = P[static_cast<size_t>(u)];
          const Eigen::Vector3d& pv = P[static_cast<size_t>(v)];
          const double dx = pu[0] - pv[0], dy = pu[1] - pv[1], dz = pu[2] - pv[2];
          const double len = dx * dx + dy * dy + dz * dz;
          // (Only finite lengths: the scan this replaces took an edge only when len < infinity.)
          if (len < std::numeric_limits<double>::infinity())
            candidates.push_back({len, static_cast<int>(3 * f) + k, u, v});
        }
      }
      stale = false, sorted = next = 0, want = 64;
    }
    int bu = -1, bv = -1;
    while (bu < 0) {
      if (next == sorted) {
        if (sorted == candidates.size()) break;
        const size_t n = std::min(candidates.size(), sorted + want);
        std::partial_sort(candidates.begin() + static_cast<std::ptrdiff_t>(sorted),
                          candidates.begin() + static_cast<std::ptrdiff_t>(n), candidates.end());
        sorted = n, want *= 4;
      }
      const Candidate& c = candidates[next++];
      if (!rejected.count({c.u, c.v})) bu = c.u, bv = c.v;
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
    mu = bu, mv = bv;
    for (int c = 0; c < 3; ++c) mid[c] = 0.5 * (P[static_cast<size_t>(bu)][c] + P[static_cast<size_t>(bv)][c]);
    bool ok = common == 2;
    for (int f : vf[static_cast<size_t>(bv)]) {
      if (!ok) break;
      Eigen::Vector3i t = faces[static_cast<size_t>(f)];
      if ((t.array() == bu).any()) continue;  // removed
      const Eigen::Vector3d n0 = normal(t, false);
      for (int k = 0; k < 3; ++k)
        if (t[k] == bv) t[k] = bu;
      const Eigen::Vector3d n1 = normal(t, true);
      ok = n1.norm() > 0 && n0.dot(n1) > 0.35 * n0.norm() * n1.norm();
    }
    for (int f : vf[static_cast<size_t>(bu)]) {
      if (!ok) break;
      const Eigen::Vector3i& t = faces[static_cast<size_t>(f)];
      if ((t.array() == bv).any()) continue;
      const Eigen::Vector3d n0 = normal(t, false), n1 = normal(t, true);
      ok = n1.norm() > 0 && n0.dot(n1) > 0.35 * n0.norm() * n1.norm();
    }
    if (!ok) {
      rejected.insert({bu, bv});
      continue;
    }
    P[static_cast<size_t>(bu)] = P[static_cast<size_t>(bv)] = mid;
    std::vector<int> keep, corners;  // corners: the other vertices of the faces removed now
    for (int f : vf[static_cast<size_t>(bu)]) {
      const Eigen::Vector3i& t = faces[static_cast<size_t>(f)];
      if ((t.array() == bv).any()) {
        face_alive[static_cast<size_t>(f)] = 0;
        --alive;
        for (int k = 0; k < 3; ++k)
          if (t[k] != bu && t[k] != bv) corners.push_back(t[k]);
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
    // Only the removed faces' corners list them still (every face is in its 3 vertices' lists).
    for (int c : corners) {
      auto& list = vf[static_cast<size_t>(c)];
      list.erase(std::remove_if(list.begin(), list.end(), [&](int f) { return !face_alive[static_cast<size_t>(f)]; }),
                 list.end());
    }
    rejected.clear();
    stale = true;
  }
  // Compact, keeping the surviving vertices in their original order.
  std::vector<int> remap(P.size(), -1);
  int n = 0;
  for (size_t f = 0; f < faces.size(); ++f)
    if (face_alive[f])
      for (int k = 0; k < 3; ++k) remap[static_cast<size_t>(faces[f][k])] = 0;
  for (auto& r : remap)
    if (r == 0) r = n++;
  V.resize(n, 3);
  for (size_t i = 0; i < P.size(); ++i)
    if (remap[i] >= 0) V.row(remap[i]) = P[i].transpose();
  F.resize(alive, 3);
  int row = 0;
  for (size_t f = 0; f < faces.size(); ++f)
    if (face_alive[f]) F.row(row++) << remap[static_cast<size_t>(faces[f][0])], remap[static_cast<size_t>(faces[f][1])],
                            remap[static_cast<size_t>(faces[f][2])];
}

}  // namespace meshfix_vol_test
