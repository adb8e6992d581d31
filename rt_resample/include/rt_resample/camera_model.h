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

namespace rt_resample {

// The new camera matrix (row-major 3x3) that trades the undistorted image's valid pixels against
// its field of view, as OpenCV 4.6 computes it, for images of the calibration's size (camera.width x
// camera.height, which must be known; the new size is that size):
// - pinhole: cv::getOptimalNewCameraMatrix(K, D, size, alpha) (centerPrincipalPoint = false):
//   alpha 0 keeps only valid pixels, 1 keeps every source pixel. OpenCV's 9x9 grid (points at
//   x*W/8, y*H/8: up to W and H, not W-1, H-1), its inner / outer rectangles and its point
//   undistortion (5 fixed iterations, tangential, rational, thin-prism and tilt terms, the
//   icdist < 0 fallback) are replicated, including 4.6's float arithmetic (CV_32FC2 points,
//   Rect_<float>, (W-1)/width in float): the matrix equals cv2's (bit for bit on the test cases).
//   R is ignored (OpenCV's function has none), so with R != I alpha 0 does not guarantee valid pixels.
//   Because the grid reaches W and H, alpha 0 output borders may sample up to ~1 px past the last
//   source pixel on the right / bottom.
// - fisheye: cv::fisheye::estimateNewCameraMatrixForUndistortRectify(K, D, size, camera.R,
//   balance = alpha, new_size = size, fov_scale = 1): the four edge midpoints (w/2 and h/2 are
//   integer halves), fisheye::undistortPoints (Newton, 10 iterations, eps 1e-8), 4.6's aspect
//   handling (it scales the centre's x by fx/fy: later OpenCV differs when fx != fy).
// Unlike OpenCV, K's skew K(0,1) is honoured when undistorting (no change when it is 0) and the
// result has no skew (OpenCV would copy K(0,1) into it). Throws std::invalid_argument for an invalid
// camera, an unknown size, alpha outside [0, 1] or NaN, a fisheye edge midpoint whose undistortion
// does not converge (OpenCV would use (-1e6, -1e6)), or a degenerate result (folded border,
// non-finite or non-positive focal length).
std::array<double, 9> optimal_new_camera_matrix(const CameraModel& camera, double alpha);

// `camera` with its new camera matrix P chosen by alpha: alpha < 0 keeps the file's P (K when it
// has none: the front ends' default; no size needed), else P = optimal_new_camera_matrix(camera,
// alpha). R, K and the distortion stay. Throws std::invalid_argument for NaN or alpha > 1.
CameraModel with_alpha(const CameraModel& camera, double alpha);

}  // namespace rt_resample
