// Dropping degenerate and duplicate faces without opening the surface.
#pragma once

#include <Eigen/Core>

#include "meshfix_vol/repair_step_report.h"

namespace meshfix_vol {

// Removes faces that repeat a vertex and duplicate faces (same three vertices: one copy of a
// same-orientation duplicate stays; an opposite-orientation pair, a zero-thickness wall, goes
// entirely), each only where every edge it leaves stays with exactly two faces in opposite
// directions (the surface stays closed and manifold there). A face with three distinct but
// exactly collinear corners (zero area) is flipped with the neighbour across its longest edge,
// which splits that neighbour at the middle corner, when the new edge is not already there and
// both new faces have nonzero area (exact predicates). Unused vertices are dropped, keeping the
// order of the others. Stray faces, which share no edge with another face (a lone triangle touching
// the surface at most at its corners), are dropped too. Nothing to do: RV == V, RF == F.
RepairStepReport remove_degenerate_faces(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                         Eigen::MatrixXd& RV, Eigen::MatrixXi& RF);

}  // namespace meshfix_vol
