// Welding the corners of a triangle soup (STL, or OBJ/OFF written face by face) into a mesh.
#pragma once

#include <Eigen/Core>

#include "meshfix_vol/repair_step_report.h"

namespace meshfix_vol {

// Merges vertices closer than `tolerance` (input units; meshfix-vol passes a fraction of the mean
// edge length) into the lowest-indexed one of their cluster, then keeps a merge only where the
// result stays manifold: the faces around a merged vertex are split into fans (faces joined
// through edges that have exactly two faces), each fan keeps its own vertex (two closed fans that
// touch at one point stay apart), and clusters whose merge would give an edge more than two
// faces are not merged (two faces running a welded edge the same way are welded: the face
// orientation step flips one of them). Unused vertices are dropped. Vertices keep their input order (a removed
// vertex's successors move up); with nothing to merge and every vertex used, WV == V, WF == F.
RepairStepReport weld_vertices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double tolerance,
                               Eigen::MatrixXd& WV, Eigen::MatrixXi& WF);

// Drops the vertices no face uses, keeping the others in order; F is renumbered. Returns the
// number dropped.
int remove_unused_vertices(Eigen::MatrixXd& V, Eigen::MatrixXi& F);

}  // namespace meshfix_vol
