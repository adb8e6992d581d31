// Bent-bar test shapes with a known valid map: a box bar tessellated in parameter space and bent
// along a circular helix. Bent past a full turn with a pitch smaller than the bar's width, its ends
// interpenetrate (V_0); with a larger pitch the same surface is intersection-free (U_0). The map
// between the two bends is smooth and locally injective, so Ω has a valid answer.
#pragma once

#include <Eigen/Core>

namespace meshfix_vol_map {

struct BarSurface {
  Eigen::MatrixXd P;  // parameter-space vertices: x along the bar in [0, length], y, z in [-w/2, w/2]
  Eigen::MatrixXi F;  // outward triangles
  int cap_start_center = -1, cap_end_center = -1;  // vertex at the centre of each end cap
};

// Box [0, length] x [-width/2, width/2]², `along` segments along x, `across` (even) across.
BarSurface make_bar_surface(double length, double width, int along, int across);

// Bends parameter points: x -> angle x / radius around the z axis at radius radius - y, raised by
// pitch * angle / 2π (orientation preserving).
Eigen::MatrixXd bend_bar(const Eigen::MatrixXd& P, double radius, double pitch);

}  // namespace meshfix_vol_map
