// Reverse flow Ψ (thesis §5.4): from the intersection-free V_t* back to time 0, one stored flow
// step at a time, keeping the surface intersection-free.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "meshfix_vol/self_intersections.h"

namespace meshfix_vol {

// How a solve with some vertices fixed is done. kRefactor: zero the fixed rows and columns of
// the system (same sparsity, so the symbolic analysis is reused) and factor it numerically
// again. kSchur: keep the unconstrained factorization and add the constraints through the Schur
// complement (one back-substitution per fixed vertex). bench/meshfix_vol_bench measures both.
enum class FixedSolve { kRefactor, kSchur };

struct ReverseFlowOptions {
  int iterations = 10;        // most local-global iterations per solve
  double tolerance = 1e-3;    // ... stopping when no vertex moves more than this x mean edge
  double repulsion = 1000;    // weight of the repulsion forces between contacting faces (see
                              // add_repulsion in reverse_flow.cpp for the resolution-free units)
  double inertia = 0.001;      // dynamics: lumped masses scaled to this fraction of the ARAP diagonal
  double margin = 0;          // separation margin (normalized units); 0: exact intersection only
  int relaxation_steps = 10;  // most extra steps at t = 0 (while moving or closer than the margin)
  FixedSolve fixed_solve = FixedSolve::kRefactor;
};

struct ReverseFlowResult {
  Eigen::MatrixXd U0;              // normalized like the flow states
  bool intersection_free = false;  // exact check of U0 (always true unless something is broken)
  int steps = 0;                   // flow steps reversed (+ relaxation steps)
  int relaxation_steps = 0;
  int contact_rounds = 0;          // re-solves caused by contacts, over all steps
  long long iterations = 0;        // local-global iterations, over all solves
  int registrations_dropped = 0;   // steps whose rigid registration would have intersected
  int max_fixed_vertices = 0;      // most vertices fixed in one step
  int near_pairs = 0;              // face pairs of U0 still closer than the margin
  double min_separation = 0;       // smallest distance between vertex-disjoint faces of U0 that
                                   // are closer than the margin (margin if none)
  long long detected_pairs = 0;
  double factor_seconds = 0, solve_seconds = 0, local_seconds = 0, detect_seconds = 0,
         register_seconds = 0;
};

// states: V_0 .. V_t* from cmcf_flow (states.back() intersection-free). For k = t* .. 1, minimizes
// the spokes-and-rims ARAP energy with V_{k-1} as rest state and U_k as initial guess, plus
// dynamics (a proximity term to U_k with lumped masses, and the repulsion forces of the previous
// step), by local-global iterations. Safe contact: when the result has intersecting faces (or
// faces within the margin that moved closer), their vertices are fixed at U_k and the step is
// solved again, until no violation remains. Then U_{k-1} is rigidly registered to V_{k-1}.
// progress(done, total) after every step.
ReverseFlowResult reverse_flow(const std::vector<Eigen::MatrixXd>& states, const Eigen::MatrixXi& F,
                               const SelfIntersections& detector, const ReverseFlowOptions& options,
                               const std::function<void(int, int)>& progress = {});

}  // namespace meshfix_vol
