// Procedural closed surfaces for tests and benchmarks.
#pragma once

#include <Eigen/Core>
#include <functional>

namespace meshfix_vol {

// Capsule (tube of radius r with hemispherical caps) around the centerline c(s), s in [0, 1],
// with `rings` circles along the centerline, `segments` vertices per circle and `cap_rings`
// latitude circles per cap. Frames are parallel-transported; outward oriented.
void tube_mesh(const std::function<Eigen::Vector3d(double)>& centerline, double r, int rings,
               int segments, int cap_rings, Eigen::MatrixXd& V, Eigen::MatrixXi& F);

// Capsule of radius r along a helix of radius R (axis z) turning `turns` times while rising
// `pitch` per turn: for turns > 1 and pitch < 2r its two ends interpenetrate the other end's
// coil (the 3D elbow/U case, thesis Fig. 5.4). Valid input (no negative winding) for R > r.
void coiled_capsule(double R, double r, double turns, double pitch, int rings, int segments,
                    Eigen::MatrixXd& V, Eigen::MatrixXi& F);

// Capsule of radius r: a straight leg of length 4r, an arc of `angle` radians and bend radius R
// (centerline in the plane z = 0), another straight leg. For R < r the
// inner side is swept backwards through the bend axis and encloses a region of negative winding
// number (invalid input).
void bent_capsule(double R, double r, double angle, int rings, int segments, Eigen::MatrixXd& V,
                  Eigen::MatrixXi& F);

// Unit sphere whose upper half is pushed down by depth * (1 - x^2 - y^2)^2: for depth > 2 the top
// passes through the bottom (the "flying saucer" of thesis Fig. 5.16) and the region between the
// two sheets has winding number -1 (invalid input).
void pulled_through_sphere(double depth, int latitudes, int segments, Eigen::MatrixXd& V, Eigen::MatrixXi& F);

}  // namespace meshfix_vol
