// Camera models for undistortion and rectification maps, as OpenCV defines them (no OpenCV here):
// - pinhole with 0, 4, 5, 8, 12 or 14 distortion coefficients
//   (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tau_x tau_y]]]]: radial rational, tangential,
//   thin prism, tilted sensor), OpenCV's initUndistortRectifyMap;
// - fisheye, equidistant with k1..k4, OpenCV's fisheye::initUndistortRectifyMap.
// The map of output pixel (u, v): [X Y Z]^T = (P R)^-1 [u v 1]^T, normalized (X/Z, Y/Z), distorted,
// projected by K. P is the new camera matrix (left 3x3 of a 3x4 projection; default K), R the
// rectification rotation (default identity). Unlike OpenCV, K's skew K(0,1) is honoured, and points
// with Z <= 0 (behind the camera) map to kOutsideCoordinate.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "rt_resample/coord_map.h"
#include "rt_resample/warps.h"

namespace rt_resample {

enum class LensModel { kPinhole, kFisheye };

const char* lens_model_name(LensModel model);  // "pinhole", "fisheye"

struct CameraModel {
  LensModel model = LensModel::kPinhole;
  std::array<double, 9> K{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major camera matrix
  std::vector<double> distortion;                      // see above
  std::array<double, 9> R{1, 0, 0, 0, 1, 0, 0, 0, 1};  // rectification rotation
  std::array<double, 9> P{};                           // new camera matrix; all zero = use K
  int width = 0, height = 0;                           // calibrated image size, 0 = unknown
};

// Empty when usable; otherwise what is wrong (non-finite entries, K not a camera matrix or
// singular, a coefficient count the model does not have, R not a rotation, P R singular).
std::string validate_camera(const CameraModel& camera);

// Pixel position in the distorted image of the normalized, undistorted point (x, y).
Point2 distort_point(const CameraModel& camera, double x, double y);

// The output -> input function of the undistortion / rectification; throws std::invalid_argument
// when validate_camera fails.
PointMap undistort_rectify_map(const CameraModel& camera);

}  // namespace rt_resample
