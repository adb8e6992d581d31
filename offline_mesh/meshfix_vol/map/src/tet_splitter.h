// Edge and face splits of a tet mesh whose vertices live in one or more position spaces at once
// (the map keeps rest space U and the current deformed space in step). The new vertex is the
// midpoint (edge) or centroid (face) in every space, so a tet that is positive in a space stays
// positive there (up to rounding, which callers verify).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace meshfix_vol_map::detail {

class TetSplitter {
 public:
  // `spaces` are N x 3 position matrices with one row per vertex of T (copied in).
  TetSplitter(const Eigen::MatrixXi& T, const std::vector<Eigen::MatrixXd>& spaces);

  // Tets containing every vertex in `verts` (2 or 3 of them).
  std::vector<int> tets_with(const int* verts, int count) const;
  // Splits edge (a, b) at its midpoint; returns the new vertex.
  int split_edge(int a, int b);
  // Splits face (a, b, c) at its centroid, together with the (one or two) tets on it.
  int split_face(int a, int b, int c);

  int num_vertices() const { return static_cast<int>(star_.size()); }
  const std::array<int, 4>& tet(int t) const { return tets_[t]; }
  int num_tets() const { return static_cast<int>(tets_.size()); }
  Eigen::Vector3d position(int space, int v) const { return pos_[space][v]; }
  Eigen::MatrixXi tets() const;
  Eigen::MatrixXd positions(int space) const;

 private:
  int add_vertex(const std::vector<Eigen::Vector3d>& at);
  // New tet = copy of t with corner `from` replaced by `to`.
  void add_tet_replacing(int t, int from, int to);
  // Tet t's corner `from` becomes `to`.
  void replace_in_tet(int t, int from, int to);

  std::vector<std::array<int, 4>> tets_;
  std::vector<std::vector<int>> star_;  // vertex -> tets
  std::vector<std::vector<Eigen::Vector3d>> pos_;
};

}  // namespace meshfix_vol_map::detail
