// Bent-bar inputs for the meshfix-vol II suites, built independently of meshfix-vol I:
// V0 = a box bar bent 2π + overshoot around a helix of small pitch, so its ends interpenetrate;
// U0 = the same surface (same connectivity) bent with a pitch larger than the bar's width, so it
// is intersection-free; TetGen ("pq1.5Y", no boundary Steiner points) meshes U0.
#pragma once

#include <Eigen/Core>

#include "meshfix_vol_map/bent_bar.h"

struct BarCase {
  double radius = 3, width = 1, overshoot = 0.5;  // bend angle 2π + overshoot
  double pitch_u0 = 1.6, pitch_v0 = 0.35;
  int along = 60, across = 2;
  meshfix_vol_map::BarSurface bar;
  Eigen::MatrixXd V0, U0;  // surfaces (same F)
  Eigen::MatrixXd TU;      // tet mesh of U0: rows 0..n-1 are U0
  Eigen::MatrixXi TT;
  double angle() const;
  // Shortest path inside the V0 bar between the cap centres: tangent-arc-tangent around the
  // inner wall of the annulus, combined with the helix rise.
  double cap_to_cap_geodesic() const;
};

// Builds the case (TetGen switches default "pq1.5Y"); REQUIREs success.
BarCase make_bar_case(const BarCase& params = {}, const char* switches = "pq1.5Y");
