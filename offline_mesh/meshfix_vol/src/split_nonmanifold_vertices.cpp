#include "meshfix_vol/split_nonmanifold_vertices.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "vertex_rings.h"

namespace meshfix_vol {
using detail::find_root;

RepairStepReport split_nonmanifold_vertices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, bool closed_fans_only,
                                            Eigen::MatrixXd& RV, Eigen::MatrixXi& RF) {
  RepairStepReport r;
  r.name = closed_fans_only ? "split_vertices" : "split_vertices_after_holes";
  RV = V;
  RF = F;
  const Eigen::Index nf = F.rows();
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;  // undirected edge -> faces
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      edge_faces[std::minmax(F(f, k), F(f, (k + 1) % 3))].push_back(static_cast<int>(f));
  // Corners c = 3 f + k, joined with the corner at the same vertex across each edge at that
  // vertex with exactly two faces: the classes are the fans.
  std::vector<int> parent(static_cast<size_t>(3 * nf));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> open(static_cast<size_t>(3 * nf), 0);  // the corner has a border edge at its vertex
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      for (const int w : {F(f, (k + 1) % 3), F(f, (k + 2) % 3)}) {
        const std::vector<int>& fs = edge_faces[std::minmax(v, w)];
        if (fs.size() == 1) open[static_cast<size_t>(3 * f + k)] = 1;
        if (fs.size() != 2) continue;
        const int g = fs[0] == f ? fs[1] : fs[0];
        for (int l = 0; l < 3; ++l)
          if (F(g, l) == v)
            parent[static_cast<size_t>(find_root(parent, static_cast<int>(3 * f + k)))] = find_root(parent, 3 * g + l);
      }
    }
  // Per vertex, its fans in the order of their lowest corner (faces are visited in order).
  std::vector<std::vector<int>> fans_of(static_cast<size_t>(V.rows()));  // fan roots
  std::vector<char> fan_open(static_cast<size_t>(3 * nf), 0);              // per root
  for (Eigen::Index c = 0; c < 3 * nf; ++c) {
    const int root = find_root(parent, static_cast<int>(c));
    if (open[static_cast<size_t>(c)]) fan_open[static_cast<size_t>(root)] = 1;
    std::vector<int>& fans = fans_of[static_cast<size_t>(F(c / 3, static_cast<int>(c % 3)))];
    if (std::find(fans.begin(), fans.end(), root) == fans.end()) fans.push_back(root);
  }
  std::vector<int> new_vertex(static_cast<size_t>(3 * nf), -1);  // per root: the fan's copy
  std::vector<Eigen::RowVector3d> copies;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const std::vector<int>& fans = fans_of[static_cast<size_t>(v)];
    if (fans.size() < 2) continue;
    bool split = false;
    for (size_t i = 1; i < fans.size(); ++i) {
      if (closed_fans_only && fan_open[static_cast<size_t>(fans[i])]) continue;
      new_vertex[static_cast<size_t>(fans[i])] = static_cast<int>(V.rows() + static_cast<Eigen::Index>(copies.size()));
      copies.push_back(V.row(v));
      split = true;
    }
    // With closed_fans_only, a closed first fan beside open ones must go too: CGAL cannot add
    // faces at a vertex whose fan is already closed.
    if (closed_fans_only && !fan_open[static_cast<size_t>(fans[0])]) {
      bool other_open = false;
      for (size_t i = 1; i < fans.size(); ++i) other_open = other_open || (fan_open[static_cast<size_t>(fans[i])] && new_vertex[static_cast<size_t>(fans[i])] < 0);
      if (other_open) {
        new_vertex[static_cast<size_t>(fans[0])] = static_cast<int>(V.rows() + static_cast<Eigen::Index>(copies.size()));
        copies.push_back(V.row(v));
        split = true;
      }
    }
    if (split) ++r.count;
  }
  if (copies.empty()) {
    r.note = "every vertex has one fan";
    return r;
  }
  RV.conservativeResize(V.rows() + static_cast<Eigen::Index>(copies.size()), 3);
  for (size_t k = 0; k < copies.size(); ++k) RV.row(V.rows() + static_cast<Eigen::Index>(k)) = copies[k];
  for (Eigen::Index c = 0; c < 3 * nf; ++c) {
    const int copy = new_vertex[static_cast<size_t>(find_root(parent, static_cast<int>(c)))];
    if (copy >= 0) RF(c / 3, static_cast<int>(c % 3)) = copy;
  }
  r.vertices_added = static_cast<int>(copies.size());
  r.note = std::to_string(r.count) + (r.count == 1 ? " vertex" : " vertices") + " where separate fans of faces touch, split into " +
           std::to_string(r.count + r.vertices_added) + " (one per fan, at the same position)";
  return r;
}

}  // namespace meshfix_vol
