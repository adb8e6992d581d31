// The exact winding-number survey of a closed triangle mesh: the smallest and largest winding
// number a hair off the surface, and the regions of negative winding number grouped into folds.
// check_input's negative-winding rule and the fold repair (unfold_folds) both use it, so the
// repair is checked by exactly the test that rejects.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace meshfix_vol {

// One fold: a connected set of faces next to regions of negative winding number (faces that
// share a vertex or intersect each other belong to the same fold).
struct Fold {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // a probe in it with the fold's smallest winding
  int winding = 0;                                  // that winding number (< 0)
  std::vector<int> faces;                           // sorted
  std::vector<int> vertices;                        // the faces' vertices, sorted
};

struct WindingSurvey {
  int min_winding = 0, max_winding = 0;  // over all probes (0 when none is negative / positive)
  Eigen::Vector3d min_winding_point = Eigen::Vector3d::Zero();
  int min_winding_face = -1;             // the face the min_winding probe sits next to
  int negative_winding_faces = 0;        // faces next to a negative probe
  std::vector<Fold> folds;               // ordered by their smallest face
};

// Probes (winding_probes.h) around the faces and around every intersecting pair, winding numbers
// by exact ray casting (winding_number.h). pairs: the mesh's intersecting face pairs
// (SelfIntersections::intersecting_pairs). only_faces (#F flags, may be null): probe only next
// to these faces and around the pairs that involve one of them (a local re-check after a local
// change; the other faces still count as surface).
WindingSurvey survey_winding(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                             const std::vector<std::pair<int, int>>& pairs,
                             const std::vector<char>* only_faces = nullptr);

}  // namespace meshfix_vol
