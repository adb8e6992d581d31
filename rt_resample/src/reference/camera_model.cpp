#include "rt_resample/camera_model.h"

#include <cmath>
#include <stdexcept>

namespace rt_resample {

const char* lens_model_name(LensModel model) {
  return model == LensModel::kFisheye ? "fisheye" : "pinhole";
}

namespace {

bool finite(const std::array<double, 9>& m) {
  for (double v : m) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool is_zero(const std::array<double, 9>& m) {
  for (double v : m) {
    if (v != 0) return false;
  }
  return true;
}

std::array<double, 9> new_camera(const CameraModel& c) { return is_zero(c.P) ? c.K : c.P; }

// OpenCV's computeTiltProjectionMatrix(tau_x, tau_y).
std::array<double, 9> tilt_matrix(double tau_x, double tau_y) {
  const double cx = std::cos(tau_x), sx = std::sin(tau_x), cy = std::cos(tau_y), sy = std::sin(tau_y);
  const Projective rot_x{{1, 0, 0, 0, cx, sx, 0, -sx, cx}};
  const Projective rot_y{{cy, 0, -sy, 0, 1, 0, sy, 0, cy}};
  const Projective rxy = then(rot_x, rot_y);  // rot_y * rot_x
  const auto& r = rxy.h;
  const Projective proj_z{{r[8], 0, -r[2], 0, r[8], -r[5], 0, 0, 1}};
  return then(rxy, proj_z).h;  // proj_z * rot_y * rot_x
}

}  // namespace

std::string validate_camera(const CameraModel& c) {
  if (!finite(c.K) || !finite(c.R) || !finite(c.P)) return "calibration has a non-finite entry";
  for (double d : c.distortion) {
    if (!std::isfinite(d)) return "distortion coefficient is not finite";
  }
  if (c.K[6] != 0 || c.K[7] != 0 || c.K[8] != 1 || c.K[3] != 0)
    return "camera matrix is not of the form [fx s cx; 0 fy cy; 0 0 1]";
  if (!(c.K[0] != 0 && c.K[4] != 0)) return "camera matrix is singular (fx or fy is 0)";
  const std::size_t n = c.distortion.size();
  if (c.model == LensModel::kFisheye) {
    if (n != 4 && n != 0)
      return "fisheye model needs 4 distortion coefficients (k1..k4), got " + std::to_string(n);
  } else if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
    return "pinhole model needs 4, 5, 8, 12 or 14 distortion coefficients, got " + std::to_string(n);
  }
  // R must be a rotation (files print it with few digits: a loose tolerance).
  const auto& r = c.R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += r[k * 3 + i] * r[k * 3 + j];
      if (std::fabs(s - (i == j ? 1.0 : 0.0)) > 1e-3) return "rectification matrix R is not a rotation";
    }
  const auto p = new_camera(c);
  if (p[6] != 0 || p[7] != 0 || !(p[8] != 0)) return "projection matrix P is not a camera matrix";
  try {
    inverse(then(Projective{c.R}, Projective{p}));
  } catch (const std::invalid_argument&) {
    return "projection matrix P is singular";
  }
  return {};
}

Point2 distort_point(const CameraModel& c, double x, double y) {
  const auto& k = c.K;
  const std::vector<double>& d = c.distortion;
  auto coef = [&](std::size_t i) { return i < d.size() ? d[i] : 0.0; };
  double xd, yd;
  if (c.model == LensModel::kFisheye) {
    const double r = std::sqrt(x * x + y * y);
    const double t = std::atan(r), t2 = t * t;
    const double td = t * (1 + t2 * (coef(0) + t2 * (coef(1) + t2 * (coef(2) + t2 * coef(3)))));
    const double scale = r == 0 ? 1.0 : td / r;
    xd = x * scale;
    yd = y * scale;
  } else {
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    const double k1 = coef(0), k2 = coef(1), p1 = coef(2), p2 = coef(3), k3 = coef(4);
    const double radial = (1 + k1 * r2 + k2 * r4 + k3 * r6) / (1 + coef(5) * r2 + coef(6) * r4 + coef(7) * r6);
    xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x) + coef(8) * r2 + coef(9) * r4;
    yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y + coef(10) * r2 + coef(11) * r4;
    if (d.size() == 14 && (coef(12) != 0 || coef(13) != 0)) {
      const auto t = tilt_matrix(coef(12), coef(13));
      const double tx = t[0] * xd + t[1] * yd + t[2], ty = t[3] * xd + t[4] * yd + t[5],
                   tw = t[6] * xd + t[7] * yd + t[8];
      const double inv = tw != 0 ? 1.0 / tw : 1.0;
      xd = tx * inv;
      yd = ty * inv;
    }
  }
  return {k[0] * xd + k[1] * yd + k[2], k[4] * yd + k[5]};
}

PointMap undistort_rectify_map(const CameraModel& camera) {
  const std::string why = validate_camera(camera);
  if (!why.empty()) throw std::invalid_argument(why);
  const Projective ir = inverse(then(Projective{camera.R}, Projective{new_camera(camera)}));
  return [camera, h = ir.h](Point2 p) -> Point2 {
    const double x = h[0] * p.x + h[1] * p.y + h[2];
    const double y = h[3] * p.x + h[4] * p.y + h[5];
    const double w = h[6] * p.x + h[7] * p.y + h[8];
    if (!(w > 0)) return {kOutsideCoordinate, kOutsideCoordinate};
    const Point2 q = distort_point(camera, x / w, y / w);
    if (!std::isfinite(q.x) || !std::isfinite(q.y)) return {kOutsideCoordinate, kOutsideCoordinate};
    return q;
  };
}

}  // namespace rt_resample
