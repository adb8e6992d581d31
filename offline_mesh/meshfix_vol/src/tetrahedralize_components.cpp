#include "meshfix_vol/tetrahedralize_components.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <stdexcept>
#include <string>

#include "vertex_rings.h"

namespace meshfix_vol {

ComponentsApart components_apart(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                 const std::vector<std::pair<int, int>>& pairs) {
  ComponentsApart r;
  std::vector<int>& comp = r.component_of_face;
  r.components = detail::face_components(F, V.rows(), comp);
  r.self_intersecting.assign(static_cast<size_t>(r.components), 0);
  for (const auto& [f, g] : pairs) {
    const int c = comp[static_cast<size_t>(f)];
    if (c == comp[static_cast<size_t>(g)]) {
      ++r.within_pairs;
      r.self_intersecting[static_cast<size_t>(c)] = 1;
    } else {
      ++r.cross_pairs;
    }
  }
  // Six times the signed volume per component (divergence theorem, origin-independent for a
  // closed component), about the bounding box's centre so that float64 does not cancel it away
  // far from the origin.
  std::vector<double> volume6(static_cast<size_t>(r.components), 0.0);
  Eigen::RowVector3d o = Eigen::RowVector3d::Zero();
  if (V.rows() > 0) o = 0.5 * (V.colwise().minCoeff() + V.colwise().maxCoeff());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)) - o, b = V.row(F(f, 1)) - o, c = V.row(F(f, 2)) - o;
    volume6[static_cast<size_t>(comp[static_cast<size_t>(f)])] += a.dot(b.cross(c));
  }
  for (double v : volume6) r.inside_out += !(v > 0);
  r.apart = r.components > 1 && r.within_pairs == 0 && r.inside_out == 0;
  const long flowing = std::count(r.self_intersecting.begin(), r.self_intersecting.end(), char(1));
  r.partly = r.components > 1 && r.inside_out == 0 && flowing > 0 && flowing < r.components;
  return r;
}

void tetrahedralize_components(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                               const TetrahedralizeOptions& options, Eigen::MatrixXd& TV, Eigen::MatrixXi& TT) {
  std::vector<int> comp;
  detail::face_components(F, V.rows(), comp);
  tetrahedralize_groups(V, F, comp, options, TV, TT);
}

void tetrahedralize_groups(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<int>& comp,
                           const TetrahedralizeOptions& options, Eigen::MatrixXd& TV, Eigen::MatrixXi& TT) {
  const int n = comp.empty() ? 0 : *std::max_element(comp.begin(), comp.end()) + 1;
  std::vector<Eigen::MatrixXd> extra(static_cast<size_t>(n));   // each component's Steiner points
  std::vector<Eigen::MatrixXi> tets(static_cast<size_t>(n));    // in local indices
  std::vector<std::vector<int>> global(static_cast<size_t>(n)); // local vertex -> V's row
  std::vector<int> local(static_cast<size_t>(V.rows()), -1), owner(static_cast<size_t>(V.rows()), -1);
  // Groups must not share a vertex (its local index would be another group's): checked before
  // any TetGen call.
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const size_t v = static_cast<size_t>(F(f, k));
      const int c = comp[static_cast<size_t>(f)];
      if (owner[v] < 0) owner[v] = c;
      else if (owner[v] != c)
        throw std::invalid_argument("tetrahedralize_groups: vertex " + std::to_string(v) + " is in groups " +
                                    std::to_string(owner[v]) + " and " + std::to_string(c));
    }
  // Each group's faces, in order, from one pass (not one pass over F per group).
  std::vector<std::vector<Eigen::Index>> faces_of(static_cast<size_t>(n));
  for (Eigen::Index f = 0; f < F.rows(); ++f) faces_of[static_cast<size_t>(comp[static_cast<size_t>(f)])].push_back(f);
  Eigen::Index extra_rows = 0, tet_rows = 0;
  for (int c = 0; c < n; ++c) {
    std::vector<int>& g = global[static_cast<size_t>(c)];
    const std::vector<Eigen::Index>& faces = faces_of[static_cast<size_t>(c)];
    for (Eigen::Index f : faces) {
      for (int k = 0; k < 3; ++k) {
        const size_t v = static_cast<size_t>(F(f, k));
        int& l = local[v];
        if (l < 0) {
          l = static_cast<int>(g.size());
          g.push_back(F(f, k));
        }
      }
    }
    if (faces.empty()) continue;  // an unused group id
    Eigen::MatrixXd Vc(static_cast<Eigen::Index>(g.size()), 3);
    for (size_t i = 0; i < g.size(); ++i) Vc.row(static_cast<Eigen::Index>(i)) = V.row(g[i]);
    Eigen::MatrixXi Fc(static_cast<Eigen::Index>(faces.size()), 3);
    for (size_t i = 0; i < faces.size(); ++i)
      for (int k = 0; k < 3; ++k) Fc(static_cast<Eigen::Index>(i), k) = local[static_cast<size_t>(F(faces[i], k))];
    Eigen::MatrixXd TVc;
    Eigen::MatrixXi TTc;
    try {
      tetrahedralize(Vc, Fc, options, TVc, TTc);
    } catch (const TetGenError& e) {
      throw TetGenError("group " + std::to_string(c) + " of " + std::to_string(n) + " (" +
                        std::to_string(faces.size()) + " faces from face " + std::to_string(faces.front()) +
                        "): " + e.what());
    }
    extra[static_cast<size_t>(c)] = TVc.bottomRows(TVc.rows() - Vc.rows());
    tets[static_cast<size_t>(c)] = std::move(TTc);
    extra_rows += extra[static_cast<size_t>(c)].rows();
    tet_rows += tets[static_cast<size_t>(c)].rows();
  }
  TV.resize(V.rows() + extra_rows, 3);
  TV.topRows(V.rows()) = V;
  TT.resize(tet_rows, 4);
  Eigen::Index next_vertex = V.rows(), next_tet = 0;
  for (int c = 0; c < n; ++c) {
    const std::vector<int>& g = global[static_cast<size_t>(c)];
    const Eigen::MatrixXd& X = extra[static_cast<size_t>(c)];
    TV.middleRows(next_vertex, X.rows()) = X;
    const Eigen::MatrixXi& T = tets[static_cast<size_t>(c)];
    for (Eigen::Index t = 0; t < T.rows(); ++t)
      for (int k = 0; k < 4; ++k) {
        const int l = T(t, k);
        TT(next_tet + t, k) = l < static_cast<int>(g.size()) ? g[static_cast<size_t>(l)]
                                                              : static_cast<int>(next_vertex + (l - static_cast<int>(g.size())));
      }
    next_vertex += X.rows();
    next_tet += T.rows();
  }
}

}  // namespace meshfix_vol
