#include "meshfix_vol/reorient_components.h"

#include <Eigen/Geometry>
#include <climits>
#include <string>
#include <vector>

#include "meshfix_vol/winding_number.h"
#include "vertex_rings.h"

namespace meshfix_vol {

RepairStepReport reorient_components(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::MatrixXi& RF) {
  RepairStepReport r;
  r.name = "orientation";
  RF = F;
  std::vector<int> comp;
  const int components = detail::face_components(F, V.rows(), comp);
  std::vector<double> volume(static_cast<size_t>(components), 0.0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    volume[static_cast<size_t>(comp[static_cast<size_t>(f)])] += a.dot(b.cross(c)) / 6.0;
  }
  std::string names;
  for (int c = 0; c < components; ++c) {
    if (!(volume[static_cast<size_t>(c)] < 0)) continue;
    // Inside another component? The others' winding number at this one's vertices (points on
    // them, where it is undefined, do not count). The others are closed, so it is an integer.
    std::vector<int> own_vertices;
    std::vector<char> seen(static_cast<size_t>(V.rows()), 0);
    Eigen::MatrixXi others(F.rows(), 3);
    Eigen::Index n_others = 0, n_own = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      if (comp[static_cast<size_t>(f)] != c) {
        others.row(n_others++) = F.row(f);
        continue;
      }
      ++n_own;
      for (int k = 0; k < 3; ++k)
        if (!seen[static_cast<size_t>(F(f, k))]++) own_vertices.push_back(F(f, k));
    }
    bool nested = false;
    if (n_others > 0) {
      Eigen::MatrixXd P(static_cast<Eigen::Index>(own_vertices.size()), 3);
      for (size_t i = 0; i < own_vertices.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = V.row(own_vertices[i]);
      const Eigen::VectorXi w = winding_numbers(V, others.topRows(n_others), P);
      for (Eigen::Index i = 0; i < w.size() && !nested; ++i) nested = w(i) != 0 && w(i) != INT_MAX;
    }
    if (nested) continue;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      if (comp[static_cast<size_t>(f)] == c) std::swap(RF(f, 1), RF(f, 2));
    ++r.count;
    r.faces_flipped += static_cast<int>(n_own);
    names += (names.empty() ? "" : ", ") + std::string("component ") + std::to_string(c) + " (" +
             std::to_string(n_own) + " faces, signed volume " + std::to_string(volume[static_cast<size_t>(c)]) + ")";
  }
  if (r.count)
    r.note = std::to_string(r.count) + (r.count == 1 ? " inside-out component" : " inside-out components") +
             " reoriented, " + std::to_string(r.faces_flipped) + " faces flipped: " + names;
  else
    r.note = "no inside-out component";
  return r;
}

}  // namespace meshfix_vol
