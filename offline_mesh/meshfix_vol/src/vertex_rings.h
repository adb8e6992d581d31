// Vertex rings of a triangle mesh and one increment of umbrella smoothing over them, shared by
// the steps that move a few vertices (unfold_folds, smooth_flaps) and the advance stage's hop
// distances (advance_towards_input); face components (reorient_components, cmcf_flow's error)
// and the union-find of the steps that join corners or faces (check_input, weld_vertices,
// winding_survey, split_nonmanifold_vertices), with the corners' fans (weld_vertices,
// split_nonmanifold_vertices).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <map>
#include <utility>
#include <vector>

namespace meshfix_vol {
namespace detail {

// For each of the n vertices, its neighbours through the edges of F, sorted, each once.
inline std::vector<std::vector<int>> vertex_neighbours(const Eigen::MatrixXi& F, Eigen::Index n) {
  std::vector<std::vector<int>> nbrs(static_cast<size_t>(n));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      nbrs[static_cast<size_t>(F(f, k))].push_back(F(f, (k + 1) % 3));
      nbrs[static_cast<size_t>(F(f, k))].push_back(F(f, (k + 2) % 3));
    }
  for (auto& nb : nbrs) {
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  return nbrs;
}

// For each of the n vertices, the faces using it, in increasing order.
inline std::vector<std::vector<int>> vertex_faces(const Eigen::MatrixXi& F, Eigen::Index n) {
  std::vector<std::vector<int>> faces(static_cast<size_t>(n));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) faces[static_cast<size_t>(F(f, k))].push_back(static_cast<int>(f));
  return faces;
}

// Union-find: the root of x's set, halving the path on the way.
inline int find_root(std::vector<int>& parent, int x) {
  while (parent[static_cast<size_t>(x)] != x)
    x = parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
  return x;
}

// The fans of F's corners (c = 3 f + k, at vertex F(f, k)): each corner is joined with the corner
// at the same vertex across each edge at that vertex that has exactly two faces. Faces repeating a
// vertex count for no edge and their corners join nothing. Returns the union-find parent over all
// corners (find_root gives a corner's fan); `open`, when given, is set per corner: an edge at its
// vertex has only one face (a border). Shared by the weld (the fans of a merged vertex keep
// apart) and the vertex split.
inline std::vector<int> corner_fans(const Eigen::MatrixXi& F, std::vector<char>* open = nullptr) {
  const Eigen::Index nf = F.rows();
  auto degenerate = [&](Eigen::Index f) { return F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 2) == F(f, 0); };
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;  // undirected edge -> faces
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3 && !degenerate(f); ++k)
      edge_faces[std::minmax(F(f, k), F(f, (k + 1) % 3))].push_back(static_cast<int>(f));
  std::vector<int> parent(static_cast<size_t>(3 * nf));
  for (size_t c = 0; c < parent.size(); ++c) parent[c] = static_cast<int>(c);
  if (open) open->assign(static_cast<size_t>(3 * nf), 0);
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3 && !degenerate(f); ++k) {
      const int v = F(f, k);
      for (const int w : {F(f, (k + 1) % 3), F(f, (k + 2) % 3)}) {
        const std::vector<int>& fs = edge_faces[std::minmax(v, w)];
        if (open && fs.size() == 1) (*open)[static_cast<size_t>(3 * f + k)] = 1;
        if (fs.size() != 2) continue;
        const int g = fs[0] == f ? fs[1] : fs[0];
        for (int l = 0; l < 3; ++l)
          if (F(g, l) == v)
            parent[static_cast<size_t>(find_root(parent, static_cast<int>(3 * f + k)))] = find_root(parent, 3 * g + l);
      }
    }
  return parent;
}

// Components of the faces joined through shared vertices: comp[f] in 0..count-1, numbered in the
// order of their lowest face. n: the number of vertices.
inline int face_components(const Eigen::MatrixXi& F, Eigen::Index n, std::vector<int>& comp) {
  const std::vector<std::vector<int>> faces_of = vertex_faces(F, n);
  comp.assign(static_cast<size_t>(F.rows()), -1);
  int count = 0;
  std::vector<int> stack;
  for (Eigen::Index seed = 0; seed < F.rows(); ++seed) {
    if (comp[static_cast<size_t>(seed)] >= 0) continue;
    stack.assign(1, static_cast<int>(seed));
    comp[static_cast<size_t>(seed)] = count;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k)
        for (int g : faces_of[static_cast<size_t>(F(f, k))])
          if (comp[static_cast<size_t>(g)] < 0) {
            comp[static_cast<size_t>(g)] = count;
            stack.push_back(g);
          }
    }
    ++count;
  }
  return count;
}

// The new positions of S's vertices only (row i for S[i]), every one from Y (Jacobi); returns
// and sets as umbrella_step (smooth_flaps keeps only these rows per increment).
inline double umbrella_step_rows(const Eigen::MatrixXd& Y, const std::vector<int>& S,
                                 const std::vector<std::vector<int>>& nbrs, double step, const Eigen::MatrixXd& V,
                                 Eigen::MatrixXd& rows, double* moved = nullptr) {
  rows.resize(static_cast<Eigen::Index>(S.size()), 3);
  double disp = 0, most = 0;
  for (size_t i = 0; i < S.size(); ++i) {
    const int v = S[i];
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    for (int w : nbrs[static_cast<size_t>(v)]) c += Y.row(w);
    c /= static_cast<double>(nbrs[static_cast<size_t>(v)].size());
    const Eigen::Index r = static_cast<Eigen::Index>(i);
    rows.row(r) = Y.row(v) + step * (c - Y.row(v));
    most = std::max(most, (rows.row(r) - Y.row(v)).norm());
    disp = std::max(disp, (rows.row(r) - V.row(v)).norm());
  }
  if (moved) *moved = most;
  return disp;
}

// Z = Y with every vertex v of S moved `step` of the way to the mean of its neighbours in Y.
// Returns the largest distance of a moved vertex from its position in V (the input) and sets
// `moved` to the largest move of this increment.
inline double umbrella_step(const Eigen::MatrixXd& Y, const std::vector<int>& S,
                            const std::vector<std::vector<int>>& nbrs, double step, const Eigen::MatrixXd& V,
                            Eigen::MatrixXd& Z, double* moved = nullptr) {
  Eigen::MatrixXd rows;
  const double disp = umbrella_step_rows(Y, S, nbrs, step, V, rows, moved);
  Z = Y;
  for (size_t i = 0; i < S.size(); ++i) Z.row(S[i]) = rows.row(static_cast<Eigen::Index>(i));
  return disp;
}

}  // namespace detail
}  // namespace meshfix_vol
