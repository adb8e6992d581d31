#include "meshfix_vol_map/split_boundary_only_elements.h"

#include <algorithm>
#include <array>
#include <set>
#include <utility>

#include "meshfix_vol_map/exact_orientation.h"
#include "tet_splitter.h"

namespace meshfix_vol_map {

namespace {
long long count_boundary_only(const Eigen::MatrixXi& T, int n) {
  long long c = 0;
  for (Eigen::Index t = 0; t < T.rows(); ++t) c += (T.row(t).array() < n).all();
  return c;
}

bool pieces_positive(const detail::TetSplitter& s, const std::vector<int>& tets) {
  for (int t : tets) {
    const auto& v = s.tet(t);
    if (orient3d_exact(s.position(0, v[0]), s.position(0, v[1]), s.position(0, v[2]),
                       s.position(0, v[3])) <= 0)
      return false;
  }
  return true;
}
}  // namespace

BoundarySplitStats split_boundary_only_elements(Eigen::MatrixXd& U, Eigen::MatrixXi& T, int n,
                                                const Eigen::MatrixXi& F) {
  BoundarySplitStats st;
  st.boundary_only_tets_before = count_boundary_only(T, n);
  std::set<std::pair<int, int>> surface_edges;
  std::set<std::array<int, 3>> surface_faces;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    std::array<int, 3> k = {F(f, 0), F(f, 1), F(f, 2)};
    for (int e = 0; e < 3; ++e)
      surface_edges.insert({std::min(k[e], k[(e + 1) % 3]), std::max(k[e], k[(e + 1) % 3])});
    std::sort(k.begin(), k.end());
    surface_faces.insert(k);
  }
  // Interior edges between two surface vertices.
  std::set<std::pair<int, int>> edges;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        const int i = std::min(T(t, a), T(t, b)), j = std::max(T(t, a), T(t, b));
        if (j < n && !surface_edges.count({i, j})) edges.insert({i, j});
      }
  detail::TetSplitter s(T, std::vector<Eigen::MatrixXd>{U});
  // Split, then verify the pieces exactly: midpoints of positive tets give positive pieces, but a
  // piece that rounding made flat is reported instead of silently kept.
  auto check_pieces = [&](int m) {
    if (!pieces_positive(s, s.tets_with(&m, 1))) ++st.nonpositive_pieces;
  };
  for (const auto& [a, b] : edges) {
    check_pieces(s.split_edge(a, b));
    ++st.split_edges;
  }
  // Interior faces with three surface vertices (all their edges are surface edges now).
  std::set<std::array<int, 3>> faces;
  for (int t = 0; t < s.num_tets(); ++t) {
    const auto& v = s.tet(t);
    for (int k = 0; k < 4; ++k) {
      std::array<int, 3> f;
      int j = 0;
      for (int i = 0; i < 4; ++i)
        if (i != k) f[j++] = v[i];
      std::sort(f.begin(), f.end());
      if (f[2] < n && !surface_faces.count(f)) faces.insert(f);
    }
  }
  for (const auto& f : faces) {
    check_pieces(s.split_face(f[0], f[1], f[2]));
    ++st.split_faces;
  }
  T = s.tets();
  U = s.positions(0);
  st.boundary_only_tets_after = count_boundary_only(T, n);
  return st;
}

}  // namespace meshfix_vol_map
