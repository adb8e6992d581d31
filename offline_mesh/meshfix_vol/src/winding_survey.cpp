#include "meshfix_vol/winding_survey.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "meshfix_vol/winding_number.h"
#include "meshfix_vol/winding_probes.h"
#include "vertex_rings.h"

namespace meshfix_vol {
using detail::find_root;

WindingSurvey survey_winding(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                             const std::vector<std::pair<int, int>>& pairs,
                             const std::vector<char>* only_faces) {
  auto local = [&](int f) { return !only_faces || (*only_faces)[static_cast<size_t>(f)]; };
  std::vector<std::pair<int, int>> probed_pairs;
  for (const auto& pr : pairs)
    if (local(pr.first) || local(pr.second)) probed_pairs.push_back(pr);
  WindingProbes probes = winding_probes(V, F, probed_pairs);
  if (only_faces) {  // keep the probes next to the local faces (sector probes carry the pair's first face)
    std::vector<Eigen::Index> keep;
    const size_t face_probes = 2 * static_cast<size_t>(F.rows());
    for (size_t i = 0; i < probes.face.size(); ++i)
      if (i >= face_probes || local(probes.face[i])) keep.push_back(static_cast<Eigen::Index>(i));
    Eigen::MatrixXd P(static_cast<Eigen::Index>(keep.size()), 3);
    std::vector<int> face(keep.size()), other(keep.size());
    for (size_t k = 0; k < keep.size(); ++k) {
      P.row(static_cast<Eigen::Index>(k)) = probes.points.row(keep[k]);
      face[k] = probes.face[static_cast<size_t>(keep[k])];
      other[k] = probes.other[static_cast<size_t>(keep[k])];
    }
    probes.points = std::move(P);
    probes.face = std::move(face);
    probes.other = std::move(other);
  }
  const Eigen::VectorXi W = winding_numbers(V, F, probes.points);
  WindingSurvey s;
  std::vector<int> worst(static_cast<size_t>(F.rows()), 0);          // smallest winding next to a face
  std::vector<Eigen::Index> worst_probe(static_cast<size_t>(F.rows()), -1);
  for (Eigen::Index i = 0; i < W.size(); ++i) {
    const int w = W[i];
    if (w == std::numeric_limits<int>::max()) continue;  // on the surface: undefined
    const int f = probes.face[static_cast<size_t>(i)], g = probes.other[static_cast<size_t>(i)];
    s.max_winding = std::max(s.max_winding, w);
    // A probe around an intersection lies next to pieces of both faces of the pair.
    for (const int h : {f, g})
      if (h >= 0 && w < worst[static_cast<size_t>(h)]) worst[static_cast<size_t>(h)] = w, worst_probe[static_cast<size_t>(h)] = i;
    if (w < s.min_winding) {
      s.min_winding = w;
      s.min_winding_face = f;
      s.min_winding_point = probes.points.row(i).transpose();
    }
  }
  // Folds: the negative faces, joined where they share a vertex or intersect.
  std::vector<int> parent(static_cast<size_t>(F.rows()));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> owner(static_cast<size_t>(V.rows()), -1);  // a negative face at each vertex
  for (int f = 0; f < F.rows(); ++f) {
    if (worst[static_cast<size_t>(f)] >= 0) continue;
    ++s.negative_winding_faces;
    for (int k = 0; k < 3; ++k) {
      int& o = owner[static_cast<size_t>(F(f, k))];
      if (o < 0) o = f;
      else parent[static_cast<size_t>(find_root(parent, f))] = find_root(parent, o);
    }
  }
  for (const auto& [a, b] : probed_pairs)
    if (a != b && worst[static_cast<size_t>(a)] < 0 && worst[static_cast<size_t>(b)] < 0)
      parent[static_cast<size_t>(find_root(parent, a))] = find_root(parent, b);
  std::vector<int> fold_of(static_cast<size_t>(F.rows()), -1);
  for (int f = 0; f < F.rows(); ++f) {
    if (worst[static_cast<size_t>(f)] >= 0) continue;
    int& id = fold_of[static_cast<size_t>(find_root(parent, f))];
    if (id < 0) {
      id = static_cast<int>(s.folds.size());
      s.folds.emplace_back();
    }
    Fold& fold = s.folds[static_cast<size_t>(id)];
    fold.faces.push_back(f);
    for (int k = 0; k < 3; ++k) fold.vertices.push_back(F(f, k));
    if (worst[static_cast<size_t>(f)] < fold.winding) {
      fold.winding = worst[static_cast<size_t>(f)];
      fold.point = probes.points.row(worst_probe[static_cast<size_t>(f)]).transpose();
    }
  }
  for (Fold& fold : s.folds) {
    std::sort(fold.vertices.begin(), fold.vertices.end());
    fold.vertices.erase(std::unique(fold.vertices.begin(), fold.vertices.end()), fold.vertices.end());
  }
  return s;
}

}  // namespace meshfix_vol
