#include "meshfix_vol/split_nonmanifold_vertices.h"

#include <algorithm>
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
  std::vector<char> open;  // per corner: a border edge at its vertex
  std::vector<int> parent = detail::corner_fans(F, &open);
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
