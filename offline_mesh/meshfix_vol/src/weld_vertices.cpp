#include "meshfix_vol/weld_vertices.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>
#include <vector>

#include "vertex_rings.h"

namespace meshfix_vol {
using detail::find_root;
namespace {

using Cell = std::tuple<long long, long long, long long>;

// Faces after mapping every corner i to rep[i], then each merged vertex's faces split into fans:
// a fan's corners become the smallest input vertex among them.
Eigen::MatrixXi welded_faces(const Eigen::MatrixXi& F, const std::vector<int>& rep,
                             const std::vector<char>& merged) {
  const Eigen::Index nf = F.rows();
  Eigen::MatrixXi W(nf, 3);
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) W(f, k) = rep[static_cast<size_t>(F(f, k))];
  // The corners at merged vertices, split into fans. Faces the merge made degenerate keep the
  // cluster's vertex and join no fan (they are remove_degenerate_faces' to drop).
  std::vector<int> parent = detail::corner_fans(W);
  auto degenerate = [&](Eigen::Index f) { return W(f, 0) == W(f, 1) || W(f, 1) == W(f, 2) || W(f, 2) == W(f, 0); };
  std::vector<long long> corners;
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3 && !degenerate(f); ++k)
      if (merged[static_cast<size_t>(W(f, k))]) corners.push_back(3 * f + k);
  std::vector<int> fan_vertex(parent.size(), -1);  // per root: smallest input vertex of the fan
  for (const long long c : corners) {
    const int root = find_root(parent, static_cast<int>(c));
    const int orig = F(c / 3, static_cast<int>(c % 3));
    int& fv = fan_vertex[static_cast<size_t>(root)];
    fv = fv < 0 ? orig : std::min(fv, orig);
  }
  for (const long long c : corners)
    W(c / 3, static_cast<int>(c % 3)) = fan_vertex[static_cast<size_t>(find_root(parent, static_cast<int>(c)))];
  return W;
}

}  // namespace

int remove_unused_vertices(Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  std::vector<int> index(static_cast<size_t>(V.rows()), -1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) index[static_cast<size_t>(F(f, k))] = 0;
  int n = 0;
  for (int& i : index)
    if (i == 0) i = n++;
  const int removed = static_cast<int>(V.rows()) - n;
  if (removed == 0) return 0;
  Eigen::MatrixXd RV(n, V.cols());
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (index[static_cast<size_t>(i)] >= 0) RV.row(index[static_cast<size_t>(i)]) = V.row(i);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) F(f, k) = index[static_cast<size_t>(F(f, k))];
  V = std::move(RV);
  return removed;
}

RepairStepReport weld_vertices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double tolerance,
                               Eigen::MatrixXd& WV, Eigen::MatrixXi& WF) {
  RepairStepReport r;
  r.name = "weld";
  const Eigen::Index nv = V.rows();
  // Clusters: each vertex joins the first representative within tolerance (a grid of cells of
  // the tolerance's size; representatives only, so a cluster is at most `tolerance` wide).
  std::vector<int> rep(static_cast<size_t>(nv));
  std::iota(rep.begin(), rep.end(), 0);
  if (tolerance > 0) {
    std::map<Cell, std::vector<int>> grid;
    auto cell = [&](const Eigen::RowVector3d& p) {
      return Cell(static_cast<long long>(std::floor(p(0) / tolerance)), static_cast<long long>(std::floor(p(1) / tolerance)),
                  static_cast<long long>(std::floor(p(2) / tolerance)));
    };
    for (Eigen::Index i = 0; i < nv; ++i) {
      const Eigen::RowVector3d p = V.row(i);
      const auto [cx, cy, cz] = cell(p);
      int best = -1;
      for (long long dx = -1; dx <= 1 && best < 0; ++dx)
        for (long long dy = -1; dy <= 1 && best < 0; ++dy)
          for (long long dz = -1; dz <= 1 && best < 0; ++dz) {
            auto it = grid.find(Cell(cx + dx, cy + dy, cz + dz));
            if (it == grid.end()) continue;
            for (int j : it->second)
              if ((V.row(j) - p).norm() <= tolerance) {
                best = j;
                break;
              }
          }
      if (best >= 0) rep[static_cast<size_t>(i)] = best;
      else grid[Cell(cx, cy, cz)].push_back(static_cast<int>(i));
    }
  }
  // Merge, split into fans, and undo clusters whose merge overloads an edge (more than two
  // faces) until none does. Two faces running a welded edge the same way stay welded: the
  // face orientation step (orient_faces.h) flips one of them (CGAL's oblong-shuffled: a slit
  // of 6 edges between vertices at identical positions, its two sides written with random
  // windings, was left open and then filled as a hole, folded flat).
  for (int round = 0;; ++round) {
    std::vector<char> merged(static_cast<size_t>(nv), 0);
    for (Eigen::Index i = 0; i < nv; ++i)
      if (rep[static_cast<size_t>(i)] != i) merged[static_cast<size_t>(rep[static_cast<size_t>(i)])] = 1;
    WF = welded_faces(F, rep, merged);
    std::map<std::pair<int, int>, int> uses;  // undirected edge -> faces
    for (Eigen::Index f = 0; f < WF.rows(); ++f) {
      // A face the merge made degenerate (a repeated vertex) is remove_degenerate_faces' to drop.
      if (WF(f, 0) == WF(f, 1) || WF(f, 1) == WF(f, 2) || WF(f, 2) == WF(f, 0)) continue;
      for (int k = 0; k < 3; ++k) {
        const int a = WF(f, k), b = WF(f, (k + 1) % 3);
        ++uses[{std::min(a, b), std::max(a, b)}];
      }
    }
    std::vector<char> undo(static_cast<size_t>(nv), 0);
    bool any = false;
    for (const auto& [e, u] : uses) {
      if (u <= 2) continue;
      for (const int v : {e.first, e.second}) {
        const int root = rep[static_cast<size_t>(v)];
        if (merged[static_cast<size_t>(root)]) undo[static_cast<size_t>(root)] = 1, any = true;
      }
    }
    if (!any || round > 8) break;
    for (Eigen::Index i = 0; i < nv; ++i)
      if (undo[static_cast<size_t>(rep[static_cast<size_t>(i)])]) rep[static_cast<size_t>(i)] = static_cast<int>(i);
  }
  // Displacements: a vertex that no face uses any more was welded onto the fan vertex that took
  // its corners.
  std::vector<int> moved_to(static_cast<size_t>(nv), -1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (WF(f, k) != F(f, k)) moved_to[static_cast<size_t>(F(f, k))] = WF(f, k);
  double sum = 0;
  for (Eigen::Index i = 0; i < nv; ++i) {
    const int j = moved_to[static_cast<size_t>(i)];
    if (j < 0) continue;
    const double d = (V.row(i) - V.row(j)).norm();
    ++r.count;
    if (d > 0) ++r.vertices_moved;
    r.max_displacement = std::max(r.max_displacement, d);
    sum += d;
  }
  r.mean_displacement = r.count ? sum / r.count : 0;
  WV = V;
  const int unused_before = [&] {
    std::vector<char> used(static_cast<size_t>(nv), 0);
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) used[static_cast<size_t>(F(f, k))] = 1;
    return static_cast<int>(std::count(used.begin(), used.end(), char(0)));
  }();
  r.vertices_removed = remove_unused_vertices(WV, WF);
  r.note = std::to_string(r.count) + " vertices welded" +
           (unused_before ? ", " + std::to_string(unused_before) + " unused vertices dropped" : "");
  return r;
}

}  // namespace meshfix_vol
