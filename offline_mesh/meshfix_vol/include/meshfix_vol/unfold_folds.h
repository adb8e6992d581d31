// Repairing local folds: the smallest vertex moves that remove every region of negative winding
// number of a closed, self-intersecting triangle mesh (meshfix-vol --repair).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "meshfix_vol/repair_step_report.h"
#include "meshfix_vol/winding_survey.h"

namespace meshfix_vol {

struct UnfoldOptions {
  double max_displacement = 1.0;  // largest vertex move, in mean edge lengths (--max-repair-displacement)
  double step = 0.2;              // umbrella step per increment, fraction of (neighbour mean - vertex)
  int max_rings = 3;              // rings grown around a fold's vertices before it is refused
  // Increments past the one that clears, as a fraction of those it took (at least 2): a barely
  // clearing move leaves nearly flat triangles, and TetGen nearly flat tets, at the fold.
  double past_clearing = 0.5;
  int max_increments = 400;       // per fold and ring
  // Called after every increment: fraction of the folds done, a note ("fold 2/7, ring 0, ...").
  std::function<void(double fraction, const std::string& note)> progress;
};

// How one fold was repaired.
struct FoldRepair {
  Fold fold;                  // as found on the input
  int rings = 0;              // rings grown around the fold's vertices
  int vertices_moved = 0;
  int increments = 0;         // smoothing increments applied (cleared after `clearing_increments`)
  int clearing_increments = 0;
  double max_displacement = 0;  // input units
  double extent = 0;            // bounding box diagonal of the fold's faces, input units
};

// For each fold of (V, F) (survey_winding), umbrella-smooths the vertices of the faces bounding
// it in small increments, the rest fixed, and takes the first increment that passes the exact
// checks (found by an exponential, then a binary search over the increments): the winding survey
// around the fold (cleared when no probe there is negative) and the exact self-intersection test
// (no degenerate face; a new intersecting pair must have one face within a ring of the moved
// vertices and the other there too or next to a face that already crossed that ring: only the
// pairs around the fold may change). Then `past_clearing` of the increments again, if that state
// passes too. If the fold does not clear before some vertex has moved
// max_displacement mean edges (or the smoothing stops moving), it retries from the input with
// one more ring of vertices, up to max_rings. The result has no negative probe anywhere (a final
// global survey). Throws InvalidInput, naming the fold (point, winding, faces, vertices, extent in
// mean edges) and the displacement reached, when a fold cannot be cleared within the bound (a
// sheet pulled through the other side stays rejected). details: one entry per fold.
RepairStepReport unfold_folds(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const UnfoldOptions& options,
                              Eigen::MatrixXd& UV, std::vector<FoldRepair>* details = nullptr);

}  // namespace meshfix_vol
