// Repairing turned-over faces ("flaps"): a face folded back over two or three of its neighbours
// (meshfix-vol --repair, the step after the folds).
//
// Why (issue #16, measured on CGAL's elk): such a face encloses no negative winding, so the check
// accepts it, but it lies on top of its neighbours with its inside facing theirs; the reverse flow
// unfolds it in U_0, and the map has to fold it back: the tets on its inner side must flatten to
// nothing, and Ω stalls (elk: at s = 0.857, energy 1e12, for 120 s). elk's one flap (face 2611,
// its edges turned 179, 179 and 165 degrees) also makes all three of its intersecting pairs;
// smoothing its three vertices leaves the model intersection-free, and it maps in 0.8 s.
//
// The same step smooths crumpled vertices (crumpled_vertices.h: a vertex whose own faces overlap,
// which no locally injective map can keep): CGAL's ChineseDragon-10kv has 9 intersecting pairs,
// all at flaps and crumpled vertices; with them smoothed it has none and maps directly (Ω 4.4 s)
// where Ω used to stop at s = 0.34 after its 60 s.
#pragma once

#include <Eigen/Core>

#include "meshfix_vol/repair_step_report.h"
#include "meshfix_vol/unfold_folds.h"

namespace meshfix_vol {

struct FlapOptions {
  // A face is a flap when at least two of its edges turn by this much or more (the angle between
  // the normals of the two faces at the edge; 180 = folded flat back). Sharp CAD edges turn by
  // 90 degrees and less; a knife edge turns close to 180 along one edge of a face, not two.
  double turn_degrees = 160;
  double max_displacement = 1.0;  // largest vertex move, in mean edge lengths (--max-repair-displacement)
  double step = 0.2;              // umbrella step per increment, as UnfoldOptions::step
  double past_clearing = 0.5;     // increments past the clearing one, as UnfoldOptions::past_clearing
  int max_increments = 200;
  // Rings grown around a group whose own vertices do not clear it (crumpled vertices).
  int max_rings = 2;
  // Only flaps with an intersecting pair around them (a face touching one of their vertices):
  // the ones the reverse flow unfolds and Ω cannot fold back. An intersection-free flap is
  // tetrahedralized as it is (U_0 = V_0 there), so --repair leaves it: the smallest change.
  bool only_intersecting = true;
};

// Each group of flap faces and crumpled vertices sharing vertices (with an intersecting pair
// around it, see only_intersecting) is umbrella-smoothed (its faces' vertices and its crumpled
// vertices, the rest fixed; if that does not clear it, with one and then two rings of vertices
// around them, max_rings) in increments until no face around it is a flap and no vertex there is
// crumpled, then past_clearing of the increments
// again (better shaped triangles), the last state that passes the exact checks: no degenerate
// face, no intersecting pair that is new unless it involves a face around the group, no region
// of negative winding around the group. A group that does not clear within max_displacement, or
// whose moves fail the checks, is left as it is and named in the note (a flap is not an invalid
// input: the model may still map). UV: the result (V where nothing moved, bit for bit).
RepairStepReport smooth_flaps(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const FlapOptions& options,
                              Eigen::MatrixXd& UV);

// The flap faces of (V, F) (closed, edge-manifold), sorted.
std::vector<int> flap_faces(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double turn_degrees = 160);

}  // namespace meshfix_vol
