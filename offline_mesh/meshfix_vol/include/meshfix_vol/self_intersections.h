// All intersecting triangle pairs of a triangle mesh with fixed connectivity, for repeated use
// on moving vertex positions (every step of the forward and reverse flows).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

namespace meshfix_vol {

// A pair of faces (first < second) closer than a separation margin without intersecting.
struct NearPair {
  int first = 0, second = 0;
  double distance = 0;
};

// Everything the flows need to know about one state, from one box-intersection pass.
struct Contacts {
  std::vector<std::pair<int, int>> intersecting;  // as intersecting_pairs()
  std::vector<NearPair> near;                     // as near_pairs(), empty when margin = 0
};

class SelfIntersections {
 public:
  // F: #F x 3 faces of a closed, edge-manifold, consistently oriented mesh (check_input's
  // guarantees); the connectivity is built once.
  explicit SelfIntersections(const Eigen::MatrixXi& F);
  ~SelfIntersections();
  SelfIntersections(const SelfIntersections&) = delete;
  SelfIntersections& operator=(const SelfIntersections&) = delete;

  // Exactly the pairs CGAL::Polygon_mesh_processing::self_intersections reports for V (box
  // intersection + exact predicates; faces sharing an edge or vertex count only when they overlap
  // beyond it; a zero-area face is reported as (f, f)). Sorted, first <= second.
  std::vector<std::pair<int, int>> intersecting_pairs(const Eigen::MatrixXd& V) const;

  // Same pairs as intersecting_pairs() (and near_pairs() for margin > 0) from a single pass of
  // CGAL's box intersection over arrays with cheap bounding-box rejections before the exact
  // predicates: the fast path used at every flow step. Tests compare it with PMP's answer.
  Contacts contacts(const Eigen::MatrixXd& V, double margin = 0) const;

  // True as soon as one intersecting pair exists (cheaper than listing them all).
  bool any(const Eigen::MatrixXd& V) const;

  // Pairs of faces that share no vertex, do not intersect and whose (floating-point) distance is
  // below margin. Sorted by (first, second).
  std::vector<NearPair> near_pairs(const Eigen::MatrixXd& V, double margin) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Euclidean distance between two triangles (rows of 3x3 matrices), 0 if they intersect.
double triangle_distance(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B);

}  // namespace meshfix_vol
