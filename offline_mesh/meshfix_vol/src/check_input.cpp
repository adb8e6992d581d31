#include <Eigen/Dense>
#include "meshfix_vol/check_input.h"
#include "meshfix_vol/tetrahedralize.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "meshfix_vol/exact_predicates.h"
#include "meshfix_vol/massmatrix.h"
#include "meshfix_vol/self_intersections.h"
#include "meshfix_vol/winding_survey.h"
#include "vertex_rings.h"

namespace meshfix_vol {
using detail::find_root;
namespace {

[[noreturn]] void reject(const std::string& why) { throw InvalidInput(why); }

std::string face_str(const Eigen::MatrixXi& F, Eigen::Index f) {
  std::ostringstream s;
  s << "face " << f << " (" << F(f, 0) << ", " << F(f, 1) << ", " << F(f, 2) << ")";
  return s.str();
}

}  // namespace

std::string describe_folds(const std::vector<Fold>& folds, int max_folds, int max_items) {
  std::ostringstream s;
  s.precision(9);
  auto list = [&](const char* what, const std::vector<int>& items) {
    s << ", " << items.size() << " " << what << " ";
    for (size_t i = 0; i < items.size() && i < static_cast<size_t>(max_items); ++i) s << (i ? ", " : "") << items[i];
    if (items.size() > static_cast<size_t>(max_items)) s << " ... (" << items.size() - static_cast<size_t>(max_items) << " more)";
  };
  for (size_t k = 0; k < folds.size() && k < static_cast<size_t>(max_folds); ++k) {
    const Fold& f = folds[k];
    s << (k ? "; " : "") << "fold " << k + 1 << ": winding " << f.winding << " at (" << f.point(0) << ", "
      << f.point(1) << ", " << f.point(2) << ")";
    list(f.faces.size() == 1 ? "face" : "faces", f.faces);
    list(f.vertices.size() == 1 ? "vertex" : "vertices", f.vertices);
  }
  if (folds.size() > static_cast<size_t>(max_folds)) s << "; ... (" << folds.size() - static_cast<size_t>(max_folds) << " more folds)";
  return s.str();
}

InputReport check_input(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, bool allow_negative_winding) {
  InputReport r;
  r.vertices = static_cast<int>(V.rows());
  r.faces = static_cast<int>(F.rows());
  if (V.cols() != 3 || F.cols() != 3) reject("expected 3D vertices and triangular faces");
  if (F.rows() < 4) reject("a closed triangle mesh needs at least 4 faces, this one has " +
                           std::to_string(F.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (!V.row(i).allFinite())
      reject("vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or infinity)");
  std::vector<int> uses(static_cast<size_t>(V.rows()), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= V.rows()) reject(face_str(F, f) + " indexes a missing vertex");
    if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 2) == F(f, 0))
      reject(face_str(F, f) + " repeats a vertex (degenerate face)");
    if (collinear(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))))
      reject(face_str(F, f) + " has zero area (its corners are exactly collinear): remove or "
             "repair degenerate faces first");
    for (int k = 0; k < 3; ++k) ++uses[static_cast<size_t>(F(f, k))];
  }
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (uses[static_cast<size_t>(i)] == 0)
      reject("vertex " + std::to_string(i) + " is used by no face (remove unreferenced vertices)");
  // Before any flow: a surface TetGen cannot mesh at the end (issue #17: a coordinate of 1e9 beside
  // unit edges crashed it after the flows, and the message blamed the reverse flow).
  if (const std::string why = edge_extent_problem(V, F); !why.empty()) reject(why);

  // Duplicate faces: the same vertex set, whatever the order or orientation.
  {
    std::map<std::array<int, 3>, Eigen::Index> seen;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      std::array<int, 3> key{F(f, 0), F(f, 1), F(f, 2)};
      std::sort(key.begin(), key.end());
      auto [it, fresh] = seen.emplace(key, f);
      if (!fresh)
        reject(face_str(F, f) + " duplicates face " + std::to_string(it->second) +
               " (same three vertices)");
    }
  }

  // Edges: each undirected edge must have exactly two faces using it in opposite directions.
  struct EdgeUse {
    int count = 0;
    int forward = 0;  // uses as (min -> max)
    Eigen::Index face = 0;
  };
  std::unordered_map<long long, EdgeUse> edges;
  edges.reserve(static_cast<size_t>(3 * F.rows()));
  const long long n = V.rows();
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      EdgeUse& e = edges[std::min(a, b) * n + std::max(a, b)];
      ++e.count;
      e.forward += a < b;
      e.face = f;
    }
  for (const auto& [key, e] : edges) {
    const long long a = key / n, b = key % n;
    const std::string name = "edge (" + std::to_string(a) + ", " + std::to_string(b) + ")";
    if (e.count == 1)
      reject("the mesh is not closed: " + name + " of " + face_str(F, e.face) +
             " has only one face (a hole or boundary); fill holes first (--repair fills holes of up to "
             "--max-hole-edges edges)");
    if (e.count > 2)
      reject("the mesh is not edge-manifold: " + name + " is shared by " + std::to_string(e.count) +
             " faces");
    if (e.forward != 1)
      reject("the mesh is not consistently oriented: the two faces at " + name +
             " traverse it in the same direction (one of them, e.g. " + face_str(F, e.face) +
             ", is flipped; --repair flips such faces to agree with their neighbours)");
  }
  r.edges = static_cast<int>(edges.size());

  // Vertex-manifold: walking around a vertex from face to face through its edges must visit all
  // of its faces (one fan, not several cones touching at the vertex).
  {
    std::vector<std::vector<std::pair<int, int>>> star(static_cast<size_t>(V.rows()));
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        star[static_cast<size_t>(F(f, k))].emplace_back(F(f, (k + 1) % 3), F(f, (k + 2) % 3));
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      const auto& s = star[static_cast<size_t>(i)];
      std::unordered_map<int, int> next;  // outgoing link edge: from -> to
      for (const auto& [a, b] : s) next[a] = b;
      int v = s[0].first;
      size_t steps = 0;
      do {
        v = next[v];
        ++steps;
      } while (v != s[0].first && steps <= s.size());
      if (steps != s.size())
        reject("the mesh is not vertex-manifold: the faces around vertex " + std::to_string(i) +
               " form more than one fan (surfaces touching at a single vertex; --repair splits it, one vertex per fan)");
    }
  }

  // Components (faces connected through edges) and their genus from the Euler characteristic.
  std::vector<int> parent(static_cast<size_t>(V.rows()));
  std::iota(parent.begin(), parent.end(), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 1; k < 3; ++k)
      parent[static_cast<size_t>(find_root(parent, F(f, k)))] = find_root(parent, F(f, 0));
  std::map<int, int> component_of_root;
  std::vector<int> comp(static_cast<size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const int root = find_root(parent, static_cast<int>(i));
    auto it = component_of_root.emplace(root, static_cast<int>(component_of_root.size())).first;
    comp[static_cast<size_t>(i)] = it->second;
  }
  r.components = static_cast<int>(component_of_root.size());
  std::vector<long long> nv(r.components, 0), ne(r.components, 0), nf(r.components, 0);
  for (Eigen::Index i = 0; i < V.rows(); ++i) ++nv[comp[static_cast<size_t>(i)]];
  for (const auto& [key, e] : edges) ++ne[comp[static_cast<size_t>(key / n)]];
  r.signed_volume.assign(static_cast<size_t>(r.components), 0.0);
  // About the bounding box's centre: the divergence-theorem sum does not depend on the origin in
  // exact arithmetic, but in float64 far from the origin (a mesh at 1e9) it cancels to nothing.
  const Eigen::RowVector3d o = 0.5 * (V.colwise().minCoeff() + V.colwise().maxCoeff());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int c = comp[static_cast<size_t>(F(f, 0))];
    ++nf[c];
    const Eigen::Vector3d a = V.row(F(f, 0)) - o, b = V.row(F(f, 1)) - o, d = V.row(F(f, 2)) - o;
    r.signed_volume[static_cast<size_t>(c)] += a.dot(b.cross(d)) / 6.0;
  }
  for (int c = 0; c < r.components; ++c) r.genus.push_back(static_cast<int>((2 - (nv[c] - ne[c] + nf[c])) / 2));
  // A component that encloses no volume is a flat or doubled sheet, not the boundary of a solid:
  // no tet can have it as boundary, and the flows only chase its coplanar "intersections" (CGAL's
  // in.off, quad.off, plane.off: open flat patches that --repair closed by filling their hole
  // failed in cMCF after 5000 steps). "No volume": |V| <= 1e-9 A^(3/2), a thickness of ~1e-9 of
  // its size, far below TetGen's relative tolerance of 1e-8 (tetrahedralize.h).
  {
    std::vector<double> area(static_cast<size_t>(r.components), 0.0);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), d = V.row(F(f, 2));
      area[static_cast<size_t>(comp[static_cast<size_t>(F(f, 0))])] += 0.5 * (b - a).cross(d - a).norm();
    }
    for (int c = 0; c < r.components; ++c) {
      const double A = area[static_cast<size_t>(c)], vol = r.signed_volume[static_cast<size_t>(c)];
      if (std::abs(vol) <= 1e-9 * A * std::sqrt(A)) {
        Eigen::Index first = 0;
        while (comp[static_cast<size_t>(F(first, 0))] != c) ++first;
        std::ostringstream s;
        s.precision(3);
        s << "component " << c << " (from " << face_str(F, static_cast<int>(first)) << ", " << nf[c]
          << " faces) encloses no volume (signed volume " << vol << " for an area of " << A
          << "): it is a flat or doubled sheet, not the boundary of a solid (e.g. an open flat patch "
          << "closed by filling its hole), and no tetrahedral mesh can have it as its boundary";
        throw InvalidInput(s.str());
      }
    }
  }

  // Winding numbers a hair off the surface: both sides of every face, and the four sectors
  // around every piece of every intersection segment (winding_probes.h). Any region of negative
  // winding number is bounded by faces or pieces of faces, so some probe lies in it.
  const std::vector<std::pair<int, int>> pairs = SelfIntersections(F).intersecting_pairs(V);
  WindingSurvey survey = survey_winding(V, F, pairs);
  r.min_winding = survey.min_winding;
  r.max_winding = survey.max_winding;
  r.min_winding_point = survey.min_winding_point;
  r.negative_winding_faces = survey.negative_winding_faces;
  r.folds = std::move(survey.folds);
  if (r.min_winding < 0 && !allow_negative_winding) {
    const int worst = survey.min_winding_face;
    const int c = comp[static_cast<size_t>(F(worst, 0))];
    std::ostringstream s;
    const Eigen::Vector3d& at = r.min_winding_point;
    s.precision(9);
    s << "the surface encloses a region of negative winding number (" << r.min_winding
      << " at (" << at(0) << ", " << at(1) << ", " << at(2) << "), next to " << face_str(F, worst)
      << "): ";
    if (r.signed_volume[static_cast<size_t>(c)] < 0)
      s << "component " << c << " is oriented inward (signed volume "
        << r.signed_volume[static_cast<size_t>(c)] << " < 0): it is inside-out; flip its faces if it is "
        << "meant as a solid (--repair reorients an inside-out component that lies inside no other), "
        << "or place it inside another component if it is meant as a cavity";
    else
      s << "part of the surface has been pulled through another part, so inside and outside are "
           "not defined there: usually a local fold (a few triangles turned over their "
           "neighbours), or a sheet pulled through the other side (the flying saucer of the "
           "thesis, Fig. 5.16). Meshing such a region is ill-posed: no tetrahedral mesh with "
           "positive tets can have this surface as its boundary";
    s << ". " << r.folds.size() << (r.folds.size() == 1 ? " fold: " : " folds: ") << describe_folds(r.folds)
      << " (" << r.negative_winding_faces << " faces bound such regions; --allow-negative-winding "
      << "proceeds anyway, e.g. to U_0 and its tets with --stop-after tets, but no map onto this "
      << "surface with positive tets exists)";
    throw NegativeWindingInput(s.str(), r);
  }
  return r;
}

}  // namespace meshfix_vol
