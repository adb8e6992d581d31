#include "meshfix_vol/remove_degenerate_faces.h"

#include <algorithm>
#include <array>
#include <map>
#include <utility>
#include <vector>

#include "meshfix_vol/exact_predicates.h"
#include "meshfix_vol/weld_vertices.h"

namespace meshfix_vol {
namespace {

using Key = std::array<int, 3>;

Key sorted_key(const Eigen::MatrixXi& F, Eigen::Index f) {
  Key k{F(f, 0), F(f, 1), F(f, 2)};
  std::sort(k.begin(), k.end());
  return k;
}

// Directed edge uses of the kept faces.
std::map<std::pair<int, int>, int> directed_uses(const Eigen::MatrixXi& F, const std::vector<char>& keep) {
  std::map<std::pair<int, int>, int> uses;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (keep[static_cast<size_t>(f)])
      for (int k = 0; k < 3; ++k)
        if (F(f, k) != F(f, (k + 1) % 3)) ++uses[{F(f, k), F(f, (k + 1) % 3)}];
  return uses;
}

// An edge is fine when it has exactly one use each way, or none at all.
bool edge_ok(const std::map<std::pair<int, int>, int>& uses, int a, int b) {
  auto get = [&](int x, int y) {
    auto it = uses.find({x, y});
    return it == uses.end() ? 0 : it->second;
  };
  const int ab = get(a, b), ba = get(b, a);
  return (ab == 1 && ba == 1) || (ab == 0 && ba == 0);
}

}  // namespace

RepairStepReport remove_degenerate_faces(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                         Eigen::MatrixXd& RV, Eigen::MatrixXi& RF) {
  RepairStepReport r;
  r.name = "degenerate_faces";
  Eigen::MatrixXi G = F;
  const Eigen::Index nf = F.rows();
  // 1. Zero-area faces with distinct corners: flip with the neighbour across the longest edge.
  int flipped = 0, refused = 0;
  {
    std::map<std::pair<int, int>, int> face_of;  // directed edge -> face
    for (Eigen::Index f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) face_of[{G(f, k), G(f, (k + 1) % 3)}] = static_cast<int>(f);
    for (Eigen::Index f = 0; f < nf; ++f) {
      const int a0 = G(f, 0), b0 = G(f, 1), c0 = G(f, 2);
      if (a0 == b0 || b0 == c0 || c0 == a0 || !collinear(V.row(a0), V.row(b0), V.row(c0))) continue;
      // Longest edge (a, b), middle corner c.
      int k = 0;
      double best = -1;
      for (int j = 0; j < 3; ++j) {
        const double l = (V.row(G(f, j)) - V.row(G(f, (j + 1) % 3))).squaredNorm();
        if (l > best) best = l, k = j;
      }
      const int a = G(f, k), b = G(f, (k + 1) % 3), c = G(f, (k + 2) % 3);
      auto it = face_of.find({b, a});
      bool ok = it != face_of.end() && it->second != f;
      int g = ok ? it->second : -1, d = -1;
      if (ok) {
        for (int j = 0; j < 3; ++j)
          if (G(g, j) != a && G(g, j) != b) d = G(g, j);
        ok = d >= 0 && d != c && face_of.find({c, d}) == face_of.end() && face_of.find({d, c}) == face_of.end() &&
             !collinear(V.row(c), V.row(a), V.row(d)) && !collinear(V.row(c), V.row(d), V.row(b));
      }
      if (!ok) {
        ++refused;
        continue;
      }
      // (a, b, c) + (b, a, d) -> (c, a, d) + (c, d, b): the same boundary a->d->b->c->a.
      for (const int h : {static_cast<int>(f), g})
        for (int j = 0; j < 3; ++j) face_of.erase({G(h, j), G(h, (j + 1) % 3)});
      G.row(f) << c, a, d;
      G.row(g) << c, d, b;
      for (const int h : {static_cast<int>(f), g})
        for (int j = 0; j < 3; ++j) face_of[{G(h, j), G(h, (j + 1) % 3)}] = h;
      ++flipped;
    }
  }
  // 2. Faces repeating a vertex and duplicates: candidates to drop.
  std::vector<char> keep(static_cast<size_t>(nf), 1);
  std::map<Key, std::vector<int>> copies;
  for (Eigen::Index f = 0; f < nf; ++f) {
    if (G(f, 0) == G(f, 1) || G(f, 1) == G(f, 2) || G(f, 2) == G(f, 0)) keep[static_cast<size_t>(f)] = 0;
    else copies[sorted_key(G, f)].push_back(static_cast<int>(f));
  }
  auto orientation = [&](int f) {  // +1 when (G(f,0), G(f,1), G(f,2)) is an even permutation of its sorted key
    const Key k = sorted_key(G, f);
    const int i = static_cast<int>(std::find(k.begin(), k.end(), G(f, 0)) - k.begin());
    return G(f, 1) == k[static_cast<size_t>((i + 1) % 3)] ? 1 : -1;
  };
  for (const auto& [key, fs] : copies) {
    if (fs.size() < 2) continue;
    int plus = 0, minus = 0;
    for (int f : fs) (orientation(f) > 0 ? plus : minus)++;
    // Keep the surplus orientation once (none when they cancel: a zero-thickness wall).
    const int keep_sign = plus > minus ? 1 : plus < minus ? -1 : 0;
    bool kept = false;
    for (int f : fs) {
      if (!kept && keep_sign != 0 && orientation(f) == keep_sign) {
        kept = true;
        continue;
      }
      keep[static_cast<size_t>(f)] = 0;
    }
  }
  // Restore dropped faces whose edges do not end up closed and manifold.
  for (int round = 0; round < 4; ++round) {
    const auto uses = directed_uses(G, keep);
    bool changed = false;
    for (Eigen::Index f = 0; f < nf; ++f) {
      if (keep[static_cast<size_t>(f)]) continue;
      if (G(f, 0) == G(f, 1) && G(f, 1) == G(f, 2)) continue;  // a point: no edge to keep closed
      bool ok = true;
      for (int k = 0; k < 3; ++k) ok = ok && edge_ok(uses, G(f, k), G(f, (k + 1) % 3));
      if (!ok && copies.count(sorted_key(G, f))) {  // a duplicate: keeping it cannot be worse
        keep[static_cast<size_t>(f)] = 1;
        changed = true;
      }
    }
    if (!changed) break;
  }
  // 3. Stray faces: no edge shared with another face (a lone triangle touching the surface at
  // most at its corners). It bounds nothing; left in, the hole step would close its back into a
  // zero-volume pillow (a duplicate face) or a loop through one vertex twice.
  int stray = 0;
  {
    std::map<std::pair<int, int>, int> edge_faces;
    for (Eigen::Index f = 0; f < nf; ++f)
      if (keep[static_cast<size_t>(f)])
        for (int k = 0; k < 3; ++k)
          ++edge_faces[std::minmax(G(f, k), G(f, (k + 1) % 3))];
    for (Eigen::Index f = 0; f < nf; ++f) {
      if (!keep[static_cast<size_t>(f)]) continue;
      bool alone = true;
      for (int k = 0; k < 3 && alone; ++k) alone = edge_faces[std::minmax(G(f, k), G(f, (k + 1) % 3))] == 1;
      if (alone) {
        keep[static_cast<size_t>(f)] = 0;
        ++stray;
      }
    }
  }
  int dropped = 0;
  RF.resize(nf, 3);
  Eigen::Index n = 0;
  for (Eigen::Index f = 0; f < nf; ++f)
    if (keep[static_cast<size_t>(f)]) RF.row(n++) = G.row(f);
    else ++dropped;
  RF.conservativeResize(n, 3);
  RV = V;
  r.vertices_removed = remove_unused_vertices(RV, RF);
  r.count = dropped + flipped;
  r.faces_removed = dropped;
  r.note = std::to_string(dropped) + " faces dropped (" + std::to_string(stray) + " of them stray: no edge shared), " +
           std::to_string(flipped) + " zero-area faces flipped" +
           (refused ? ", " + std::to_string(refused) + " zero-area faces left (no flip keeps the surface manifold)" : "");
  return r;
}

}  // namespace meshfix_vol
