// Probe points for finding every region of negative winding number of a closed,
// self-intersecting triangle mesh.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace meshfix_vol {

struct WindingProbes {
  Eigen::MatrixXd points;   // #P x 3
  std::vector<int> face;    // #P: the face each probe sits next to
  std::vector<int> other;   // #P: for a probe around an intersection, the pair's other face; else -1
};

// Points a hair off the surface that together touch every region of constant winding number
// that the surface bounds, so that the smallest winding number among them is the smallest of the
// whole mesh. A region is bounded by pieces of faces; a piece that is a whole face (no other face
// crosses it) is reached by probes on both sides of its centroid. Any other piece ends at an
// intersection segment, around which the two crossing faces cut space into four sectors: each
// region adjacent to such a piece is one of those sectors, probed at the middle of every part
// of the segment between its crossings with third faces (at two distances, along the sectors'
// bisectors). The centroid probes alone miss regions that lie next to parts of crossing faces
// only (a sliver between two folded sheets: CGAL's bull decimated to 750 faces has one).
// V, F: the mesh; pairs: its intersecting face pairs (SelfIntersections::intersecting_pairs).
// Coplanar overlapping pairs get a barycentric grid of probes on both sides of both faces.
WindingProbes winding_probes(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                             const std::vector<std::pair<int, int>>& pairs);

}  // namespace meshfix_vol
