// meshfix-vol --repair: the smallest change that makes a triangle mesh meshable, in six steps
// (weld_vertices, remove_degenerate_faces, fill_holes, reorient_components, unfold_folds,
// smooth_flaps), each reported.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "meshfix_vol/repair_step_report.h"
#include "meshfix_vol/smooth_flaps.h"
#include "meshfix_vol/unfold_folds.h"

namespace meshfix_vol {

struct RepairOptions {
  double weld_tolerance = 1e-3;  // in mean edge lengths
  int max_hole_edges = 100;      // larger holes are refused
  UnfoldOptions unfold;          // unfold.max_displacement: --max-repair-displacement
  FlapOptions flaps;             // its max_displacement is unfold.max_displacement's (one bound)
};

struct RepairReport {
  std::vector<RepairStepReport> steps;  // weld, degenerate_faces, holes, orientation, folds, flaps (in that order)
  std::vector<FoldRepair> folds;        // per fold (unfold_folds)
  double mean_edge = 0, bbox_diagonal = 0;  // of the input: the units of the displacements
  int input_vertices = 0, input_faces = 0, vertices = 0, faces = 0;
  bool changed = false;  // false: the output is the input, bit for bit
  std::string refused;   // why a step refused (the steps before it are in `steps`), "" = not refused
};

// Runs the six steps on (V, F) into (RV, RF). Throws InvalidInput (from a step) when a repair
// is refused: a hole above the bound, a fold that needs more than the displacement bound, a
// surface the steps cannot make manifold. step_done(report) after each step.
RepairReport repair_surface(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const RepairOptions& options,
                            Eigen::MatrixXd& RV, Eigen::MatrixXi& RF,
                            const std::function<void(const RepairStepReport&)>& step_done = {});

// One line per step for stderr: "weld: 12 vertices welded; 12 vertices moved, max 0.0001 / mean
// 2e-05 mean edges (3e-07 / 5e-08 bbox diagonals), faces +0 -0".
std::string repair_step_summary(const RepairStepReport& step, double mean_edge, double bbox_diagonal);

// The report's "repair" object: changed, refused (null or the reason; the steps done before it
// are listed), mean_edge, bbox_diagonal, counts before and after, and per step
// name, count, vertices_moved/_removed/_added, faces_added/_removed, max/mean displacement in
// mean edges and in bbox diagonals, note; then the folds (point, winding, faces, vertices,
// rings, vertices_moved, max_displacement_mean_edges, extent_mean_edges).
std::string repair_report_json(const RepairReport& report);

}  // namespace meshfix_vol
