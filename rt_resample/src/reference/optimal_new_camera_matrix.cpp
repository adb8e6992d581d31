// The new camera matrix chosen by alpha, as OpenCV 4.6 computes it (no OpenCV here):
// - pinhole: cv::getOptimalNewCameraMatrix (calibration.cpp cvGetOptimalNewCameraMatrix with
//   icvGetRectangles, centerPrincipalPoint = false) and the cvUndistortPoints it calls
//   (undistort.dispatch.cpp cvUndistortPointsInternal, criteria COUNT 5);
// - fisheye: cv::fisheye::estimateNewCameraMatrixForUndistortRectify and the
//   cv::fisheye::undistortPoints it calls (criteria MAX_ITER + EPS, 10, 1e-8).
// OpenCV 4.6's icvGetRectangles keeps its points in float (CV_32FC2: every undistorted point is
// rounded to float) and computes the rectangles and (W - 1) / width in float; that is replicated
// step by step below (the float casts are deliberate), so the matrices equal cv2's.
// Pinhole without coefficients: OpenCV's C path (no distCoeffs) skips the iteration; cv2 itself
// wants a vector, and 4 zeros give the same points. Fisheye without coefficients: k1..k4 = 0.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "rt_resample/camera_model.h"

namespace rt_resample {

namespace {

using Mat3 = std::array<double, 9>;

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += a[i * 3 + k] * b[k * 3 + j];
      c[i * 3 + j] = s;
    }
  return c;
}

Mat3 transpose(const Mat3& a) { return {a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]}; }

// OpenCV's computeTiltProjectionMatrix(tau_x, tau_y, ..., invMatTilt): the inverse of the tilt
// that distort_point applies, in OpenCV's closed form.
Mat3 inverse_tilt_matrix(double tau_x, double tau_y) {
  const double cx = std::cos(tau_x), sx = std::sin(tau_x), cy = std::cos(tau_y), sy = std::sin(tau_y);
  const Mat3 rot_x{1, 0, 0, 0, cx, sx, 0, -sx, cx};
  const Mat3 rot_y{cy, 0, -sy, 0, 1, 0, sy, 0, cy};
  const Mat3 rxy = multiply(rot_y, rot_x);
  const double inv = 1. / rxy[8];
  const Mat3 inv_proj_z{inv, 0, inv * rxy[2], 0, inv, inv * rxy[5], 0, 0, 1};
  return multiply(transpose(rxy), inv_proj_z);
}

// Normalized coordinates of pixel (u, v) under K. OpenCV ignores K's skew; this project honours it
// (see camera_model.h), which changes nothing when the skew is 0: (u - cx - 0 * y) == (u - cx).
struct Normalized {
  double x, y;
};

// cvUndistortPointsInternal for one point, R and P absent (RR = identity), criteria COUNT 5.
Normalized undistort_pinhole(const CameraModel& c, double u, double v) {
  const Mat3& K = c.K;
  const double ifx = 1. / K[0], ify = 1. / K[4], cx = K[2], cy = K[5];
  double y = (v - cy) * ify;
  double x = (u - cx - K[1] * y) * ifx;
  if (c.distortion.empty()) return {x, y};  // OpenCV: no distCoeffs, no iteration
  double k[14] = {0};
  for (std::size_t i = 0; i < c.distortion.size() && i < 14; ++i) k[i] = c.distortion[i];
  Mat3 inv_tilt{1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (k[12] != 0 || k[13] != 0) inv_tilt = inverse_tilt_matrix(k[12], k[13]);
  const double ux = inv_tilt[0] * x + inv_tilt[1] * y + inv_tilt[2];
  const double uy = inv_tilt[3] * x + inv_tilt[4] * y + inv_tilt[5];
  const double uw = inv_tilt[6] * x + inv_tilt[7] * y + inv_tilt[8];
  const double inv_proj = uw != 0 ? 1. / uw : 1;
  const double x0 = inv_proj * ux, y0 = inv_proj * uy;
  x = x0;
  y = y0;
  for (int j = 0; j < 5; ++j) {  // OpenCV's default: 5 iterations, no convergence test
    const double r2 = x * x + y * y;
    const double icdist = (1 + ((k[7] * r2 + k[6]) * r2 + k[5]) * r2) / (1 + ((k[4] * r2 + k[1]) * r2 + k[0]) * r2);
    if (icdist < 0) {  // OpenCV 4.6 (undistortPoints.regression_14583): the distorted point, untilted no more
      y = (v - cy) * ify;
      x = (u - cx - K[1] * y) * ifx;
      break;
    }
    const double delta_x = 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x) + k[8] * r2 + k[9] * r2 * r2;
    const double delta_y = k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y + k[10] * r2 + k[11] * r2 * r2;
    x = (x0 - delta_x) * icdist;
    y = (y0 - delta_y) * icdist;
  }
  return {x, y};
}

std::array<double, 9> pinhole_matrix(const CameraModel& c, double alpha) {
  // icvGetRectangles(K, D, R = 0, P = 0, size): a 9 x 9 grid up to W and H (not W - 1), in float.
  constexpr int N = 9;
  const int w = c.width, h = c.height;
  float pts[N * N][2];
  for (int y = 0, k = 0; y < N; ++y)
    for (int x = 0; x < N; ++x, ++k) {
      const float u = static_cast<float>(x) * static_cast<float>(w) / static_cast<float>(N - 1);
      const float v = static_cast<float>(y) * static_cast<float>(h) / static_cast<float>(N - 1);
      const Normalized p = undistort_pinhole(c, u, v);
      pts[k][0] = static_cast<float>(p.x);  // CV_32FC2 destination
      pts[k][1] = static_cast<float>(p.y);
    }
  float ix0 = -FLT_MAX, ix1 = FLT_MAX, iy0 = -FLT_MAX, iy1 = FLT_MAX;
  float ox0 = FLT_MAX, ox1 = -FLT_MAX, oy0 = FLT_MAX, oy1 = -FLT_MAX;
  for (int y = 0, k = 0; y < N; ++y)
    for (int x = 0; x < N; ++x, ++k) {
      const float px = pts[k][0], py = pts[k][1];
      ox0 = std::min(ox0, px);
      ox1 = std::max(ox1, px);
      oy0 = std::min(oy0, py);
      oy1 = std::max(oy1, py);
      if (x == 0) ix0 = std::max(ix0, px);
      if (x == N - 1) ix1 = std::min(ix1, px);
      if (y == 0) iy0 = std::max(iy0, py);
      if (y == N - 1) iy1 = std::min(iy1, py);
    }
  // Rect_<float>(x, y, x1 - x0, y1 - y0): the widths are float differences.
  const float inner_w = ix1 - ix0, inner_h = iy1 - iy0, outer_w = ox1 - ox0, outer_h = oy1 - oy0;
  if (!(inner_w > 0 && inner_h > 0 && outer_w > 0 && outer_h > 0) || !std::isfinite(outer_w) ||
      !std::isfinite(outer_h))
    throw std::invalid_argument(
        "optimal new camera matrix: the undistorted image border folds over (distortion too strong for "
        "OpenCV's 5-iteration point undistortion)");
  // cvGetOptimalNewCameraMatrix: (newImgSize.width - 1) / inner.width is int / float, a float
  // division; the products with the rectangle's float corners are in double.
  const double fx0 = static_cast<float>(w - 1) / inner_w;
  const double fy0 = static_cast<float>(h - 1) / inner_h;
  const double cx0 = -fx0 * static_cast<double>(ix0);
  const double cy0 = -fy0 * static_cast<double>(iy0);
  const double fx1 = static_cast<float>(w - 1) / outer_w;
  const double fy1 = static_cast<float>(h - 1) / outer_h;
  const double cx1 = -fx1 * static_cast<double>(ox0);
  const double cy1 = -fy1 * static_cast<double>(oy0);
  // OpenCV copies K and overwrites fx, fy, cx, cy: its K(0,1) would survive unscaled. The new
  // camera is a virtual pinhole: no skew here (equal to cv2's when K has none).
  return {fx0 * (1 - alpha) + fx1 * alpha, 0, cx0 * (1 - alpha) + cx1 * alpha,
          0, fy0 * (1 - alpha) + fy1 * alpha, cy0 * (1 - alpha) + cy1 * alpha,
          0, 0, 1};
}

// cv::fisheye::undistortPoints(p, K, D, R) for one point, default criteria (MAX_ITER + EPS, 10,
// 1e-8). Throws where OpenCV returns (-1e6, -1e6) (no convergence, or theta flipped sign).
Normalized undistort_fisheye(const CameraModel& c, double u, double v) {
  const Mat3& K = c.K;
  double k[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < c.distortion.size() && i < 4; ++i) k[i] = c.distortion[i];
  const double py = (v - K[5]) / K[4];
  const double px = (u - K[2] - K[1] * py) / K[0];  // skew: see Normalized
  double theta_d = std::sqrt(px * px + py * py);
  constexpr double kPi = 3.14159265358979323846;
  theta_d = std::min(std::max(-kPi / 2., theta_d), kPi / 2.);
  constexpr double kEps = 1e-8;
  constexpr int kMaxCount = 10;
  bool converged = false;
  double theta = theta_d, scale = 0.0;
  if (std::fabs(theta_d) > kEps) {
    for (int j = 0; j < kMaxCount; ++j) {
      const double theta2 = theta * theta, theta4 = theta2 * theta2, theta6 = theta4 * theta2,
                   theta8 = theta6 * theta2;
      const double k0_theta2 = k[0] * theta2, k1_theta4 = k[1] * theta4, k2_theta6 = k[2] * theta6,
                   k3_theta8 = k[3] * theta8;
      const double theta_fix = (theta * (1 + k0_theta2 + k1_theta4 + k2_theta6 + k3_theta8) - theta_d) /
                               (1 + 3 * k0_theta2 + 5 * k1_theta4 + 7 * k2_theta6 + 9 * k3_theta8);
      theta = theta - theta_fix;
      if (std::fabs(theta_fix) < kEps) {
        converged = true;
        break;
      }
    }
    scale = std::tan(theta) / theta_d;
  } else {
    converged = true;
  }
  const bool theta_flipped = (theta_d < 0 && theta > 0) || (theta_d > 0 && theta < 0);
  if (!converged || theta_flipped)
    throw std::invalid_argument(
        "optimal new camera matrix: the fisheye undistortion of an image edge midpoint does not converge");
  const double ux = px * scale, uy = py * scale;
  const Mat3& R = c.R;
  const double rx = R[0] * ux + R[1] * uy + R[2];
  const double ry = R[3] * ux + R[4] * uy + R[5];
  const double rw = R[6] * ux + R[7] * uy + R[8];
  return {rx / rw, ry / rw};
}

std::array<double, 9> fisheye_matrix(const CameraModel& c, double balance) {
  const int w = c.width, h = c.height;
  balance = std::min(std::max(balance, 0.0), 1.0);
  // The four edge midpoints, with OpenCV's integer halves (w/2, h/2) and its full W, H.
  const double src[4][2] = {{double(w / 2), 0}, {double(w), double(h / 2)}, {double(w / 2), double(h)}, {0, double(h / 2)}};
  double pts[4][2];
  for (int i = 0; i < 4; ++i) {
    const Normalized p = undistort_fisheye(c, src[i][0], src[i][1]);
    pts[i][0] = p.x;
    pts[i][1] = p.y;
  }
  double cn[2] = {0, 0};  // cv::mean: the sum times 1/4
  for (int i = 0; i < 4; ++i) {
    cn[0] += pts[i][0];
    cn[1] += pts[i][1];
  }
  cn[0] *= 1. / 4;
  cn[1] *= 1. / 4;
  const double aspect_ratio = c.K[0] / c.K[4];
  // "convert to identity ratio": OpenCV 4.6 scales the centre's x (cn[0]), not its y, by fx / fy,
  // while it scales the points' y. Replicated, so the matrix equals 4.6's also for fx != fy (later
  // OpenCV versions scale cn[1]: their matrices differ when fx != fy).
  cn[0] *= aspect_ratio;
  for (auto& p : pts) p[1] *= aspect_ratio;
  double minx = DBL_MAX, miny = DBL_MAX, maxx = -DBL_MAX, maxy = -DBL_MAX;
  for (const auto& p : pts) {
    miny = std::min(miny, p[1]);
    maxy = std::max(maxy, p[1]);
    minx = std::min(minx, p[0]);
    maxx = std::max(maxx, p[0]);
  }
  const double f1 = w * 0.5 / (cn[0] - minx);
  const double f2 = w * 0.5 / (maxx - cn[0]);
  const double f3 = h * 0.5 * aspect_ratio / (cn[1] - miny);
  const double f4 = h * 0.5 * aspect_ratio / (maxy - cn[1]);
  const double fmin = std::min(f1, std::min(f2, std::min(f3, f4)));
  const double fmax = std::max(f1, std::max(f2, std::max(f3, f4)));
  const double f = balance * fmin + (1.0 - balance) * fmax;  // fov_scale = 1
  double new_f[2] = {f, f};
  double new_c[2] = {-cn[0] * f + w * 0.5, -cn[1] * f + h * aspect_ratio * 0.5};
  new_f[1] /= aspect_ratio;
  new_c[1] /= aspect_ratio;
  // new_size = image_size: OpenCV's rx = ry = 1 scaling is exact, left out.
  return {new_f[0], 0, new_c[0], 0, new_f[1], new_c[1], 0, 0, 1};
}

}  // namespace

std::array<double, 9> optimal_new_camera_matrix(const CameraModel& camera, double alpha) {
  if (!(alpha >= 0 && alpha <= 1))
    throw std::invalid_argument("optimal new camera matrix: alpha must be in [0, 1], got " + std::to_string(alpha));
  if (camera.width <= 0 || camera.height <= 0)
    throw std::invalid_argument(
        "optimal new camera matrix: the calibrated image size is unknown (image_width / image_height)");
  const std::string why = validate_camera(camera);
  if (!why.empty()) throw std::invalid_argument(why);
  std::array<double, 9> p = camera.model == LensModel::kFisheye ? fisheye_matrix(camera, alpha)
                                                                 : pinhole_matrix(camera, alpha);
  for (double v : p) {
    if (!std::isfinite(v)) throw std::invalid_argument("optimal new camera matrix: not finite");
  }
  if (!(p[0] > 0 && p[4] > 0))
    throw std::invalid_argument("optimal new camera matrix: non-positive focal length");
  return p;
}

CameraModel with_alpha(const CameraModel& camera, double alpha) {
  if (std::isnan(alpha)) throw std::invalid_argument("alpha is not a number");
  if (alpha < 0) return camera;
  CameraModel out = camera;
  out.P = optimal_new_camera_matrix(camera, alpha);
  return out;
}

}  // namespace rt_resample
