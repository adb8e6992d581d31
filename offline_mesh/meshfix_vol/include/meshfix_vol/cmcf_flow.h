// Forward flow Φ: conformalized mean-curvature flow until the surface is intersection-free
// (thesis (4.5), §5.4 "Forward flow").
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "meshfix_vol/self_intersections.h"

namespace meshfix_vol {

// The similarity taking input coordinates to the flow's normalized ones: x_n = (x - center) * scale
// makes the surface's total area 1 and its area-weighted centroid 0.
struct Normalization {
  Eigen::RowVector3d center = Eigen::RowVector3d::Zero();
  double scale = 1;
  Eigen::MatrixXd apply(const Eigen::MatrixXd& V) const;
  Eigen::MatrixXd invert(const Eigen::MatrixXd& Vn) const;
};
Normalization unit_area_normalization(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

struct CmcfOptions {
  double time_step = 1e-4;  // δ, in units where the surface has area 1
  int max_steps = 5000;     // give up (genus > 0 shapes need not become intersection-free)
};

struct CmcfResult {
  // states[k] = V at flow time k·δ, normalized (unit area, centroid 0); states[0] is the input.
  std::vector<Eigen::MatrixXd> states;
  // pairs[k]: intersecting pairs of states[k]; -1 = "some" (steps between counts use CGAL's
  // early-exit test); 0 only for the last.
  std::vector<int> pairs;
  bool intersection_free = false;  // false: max_steps reached, states.back() still intersects
  double solve_seconds = 0, detect_seconds = 0;
  double counted_seconds = 0;    // detection time of the fully counted states
  long long detected_pairs = 0;  // pairs found in the fully counted states (pairs/s figure)
};

// Flows the normalized surface (V0n, F) with (D_t - δ L_0) x_{t+δ} = D_t x_t: L_0 the cotangent
// Laplacian of V0n (fixed), D_t the full mass matrix of the current state (updated every step),
// sparse Cholesky with the ordering computed once; after each step the surface is rescaled to
// area 1 about its centroid. Stops at the first intersection-free state t*. progress(k, pairs)
// is called after every step (pairs -1: some, not counted).
CmcfResult cmcf_flow(const Eigen::MatrixXd& V0n, const Eigen::MatrixXi& F,
                     const SelfIntersections& detector, const CmcfOptions& options,
                     const std::function<void(int, int)>& progress = {});

}  // namespace meshfix_vol
