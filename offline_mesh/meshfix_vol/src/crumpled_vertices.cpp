#include "meshfix_vol/crumpled_vertices.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <map>

#include "vertex_rings.h"

namespace meshfix_vol {
namespace {

using Eigen::Vector3d;

// Do the great-circle arcs p1-p2 and q1-q2 (unit vectors, each shorter than a half circle) cross
// at a point inside both? Either candidate point ±(n_p × n_q) of the two great circles counts.
bool arcs_cross(const Vector3d& p1, const Vector3d& p2, const Vector3d& q1, const Vector3d& q2) {
  const Vector3d np = p1.cross(p2), nq = q1.cross(q2);
  Vector3d d = np.cross(nq);
  const double len = d.norm();
  if (!(len > 1e-14 * np.norm() * nq.norm())) return false;  // the same great circle: no crossing point
  d /= len;
  for (const Vector3d& x : {d, Vector3d(-d)})
    if (p1.cross(x).dot(np) > 0 && x.cross(p2).dot(np) > 0 && q1.cross(x).dot(nq) > 0 && x.cross(q2).dot(nq) > 0)
      return true;
  return false;
}

// Is v crumpled? vfaces: the faces using v.
bool is_crumpled(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<int>& fs, int v) {
  if (fs.size() < 4) return false;  // three arcs cannot cross without sharing an end
  // The fan around v in order: face (v, a, b) leads from a to b.
  std::map<int, int> next;
  for (int f : fs) {
    int k = 0;
    while (F(f, k) != v) ++k;
    if (!next.emplace(F(f, (k + 1) % 3), F(f, (k + 2) % 3)).second) return false;  // not manifold
  }
  std::vector<int> ring;
  const int start = next.begin()->first;
  for (int w = start; ring.size() <= fs.size();) {
    ring.push_back(w);
    const auto it = next.find(w);
    if (it == next.end()) return false;  // an open fan
    w = it->second;
    if (w == start) break;
  }
  if (ring.size() != fs.size() || next.at(ring.back()) != start) return false;  // not one closed fan
  std::vector<Vector3d> link;
  for (int w : ring) {
    const Vector3d d = (V.row(w) - V.row(v)).transpose();
    const double len = d.norm();
    if (!(len > 0)) return false;
    link.push_back(d / len);
  }
  const size_t k = link.size();
  for (size_t i = 0; i < k; ++i)
    for (size_t j = i + 2; j < k; ++j) {
      if (i == 0 && j == k - 1) continue;  // adjacent through the wrap-around
      if (arcs_cross(link[i], link[(i + 1) % k], link[j], link[(j + 1) % k])) return true;
    }
  return false;
}

}  // namespace

std::vector<int> crumpled_vertices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  const auto vfaces = detail::vertex_faces(F, V.rows());
  std::vector<int> out;
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (is_crumpled(V, F, vfaces[static_cast<size_t>(v)], static_cast<int>(v))) out.push_back(static_cast<int>(v));
  return out;
}

std::vector<int> crumpled_vertices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                   const std::vector<std::vector<int>>& vertex_faces,
                                   const std::vector<int>& vertices) {
  std::vector<int> out;
  for (int v : vertices)
    if (is_crumpled(V, F, vertex_faces[static_cast<size_t>(v)], v)) out.push_back(v);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace meshfix_vol
