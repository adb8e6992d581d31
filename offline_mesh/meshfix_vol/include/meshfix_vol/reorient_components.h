// --repair's orientation step: a closed component wound inward (the whole component at winding
// number -1: an inside-out solid) gets its faces flipped, before the fold step, which would
// otherwise try to move it as a fold.
#pragma once

#include <Eigen/Core>

#include "meshfix_vol/repair_step_report.h"

namespace meshfix_vol {

// Flips every face of each component (faces connected through shared vertices) of the closed,
// consistently oriented mesh (V, F) whose signed volume is negative and that lies inside no other
// component (the exact winding number of the other components is 0 at each of its vertices not
// on them): a negative component inside another is a cavity and stays. A face (a, b, c) becomes
// (a, c, b); vertices and face order do not change, so with nothing to flip RF == F.
// count: components reoriented; faces_flipped: their faces; note names them.
RepairStepReport reorient_components(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::MatrixXi& RF);

}  // namespace meshfix_vol
