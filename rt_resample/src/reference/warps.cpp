#include "rt_resample/warps.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rt_resample {

Projective translation(double dx, double dy) { return {{1, 0, dx, 0, 1, dy, 0, 0, 1}}; }

Projective rotation(double degrees, double cx, double cy) {
  // Counter-clockwise on screen with y down is the matrix [c s; -s c] (a point to the right of the
  // centre moves up), about (cx, cy).
  const double t = degrees * M_PI / 180.0;
  const double c = std::cos(t), s = std::sin(t);
  return {{c, s, cx - c * cx - s * cy, -s, c, cy + s * cx - c * cy, 0, 0, 1}};
}

Projective affine(double a, double b, double c, double d, double e, double f) {
  return {{a, b, c, d, e, f, 0, 0, 1}};
}

Projective homography(const std::array<double, 9>& h) { return {h}; }

Projective then(const Projective& first, const Projective& second) {
  Projective r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += second.h[i * 3 + k] * first.h[k * 3 + j];
      r.h[i * 3 + j] = s;
    }
  return r;
}

Projective inverse(const Projective& t) {
  const auto& m = t.h;
  for (double v : m)
    if (!std::isfinite(v)) throw std::invalid_argument("transform has a non-finite entry");
  const double c00 = m[4] * m[8] - m[5] * m[7], c01 = m[5] * m[6] - m[3] * m[8],
               c02 = m[3] * m[7] - m[4] * m[6];
  const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
  // Singular relative to the matrix's scale, not to its largest entry (which called translate
  // 10001,0 singular): the columns are scaled to unit length, then Hadamard's ratio |det| / (|r0|
  // |r1| |r2|) of the result, in 0..1, is unchanged by scaling any row or column: 1 for any
  // translation, scale or rotation, 0 for a singular matrix.
  double col[3], row[3] = {0, 0, 0};
  for (int j = 0; j < 3; ++j) col[j] = std::hypot(m[j], m[3 + j], m[6 + j]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) row[i] += col[j] > 0 ? (m[3 * i + j] / col[j]) * (m[3 * i + j] / col[j]) : 0;
  const double scaled_det = col[0] > 0 && col[1] > 0 && col[2] > 0 ? det / col[0] / col[1] / col[2] : 0;
  if (!(std::fabs(scaled_det) > 1e-12 * std::sqrt(row[0] * row[1] * row[2])))
    throw std::invalid_argument("transform is singular (determinant " + std::to_string(det) + ")");
  Projective r;
  r.h = {c00 / det, (m[2] * m[7] - m[1] * m[8]) / det, (m[1] * m[5] - m[2] * m[4]) / det,
         c01 / det, (m[0] * m[8] - m[2] * m[6]) / det, (m[2] * m[3] - m[0] * m[5]) / det,
         c02 / det, (m[1] * m[6] - m[0] * m[7]) / det, (m[0] * m[4] - m[1] * m[3]) / det};
  return r;
}

PointMap projective_map(const Projective& forward, int input_width, int input_height) {
  const Projective inv = inverse(forward);
  const auto& f = forward.h;
  // The side of the horizon the image lies on: the sign of w' at its centre.
  const double cx = 0.5 * (input_width - 1), cy = 0.5 * (input_height - 1);
  const double side = (f[6] * cx + f[7] * cy + f[8]) >= 0 ? 1.0 : -1.0;
  return [h = inv.h, side](Point2 p) -> Point2 {
    const double x = h[0] * p.x + h[1] * p.y + h[2];
    const double y = h[3] * p.x + h[4] * p.y + h[5];
    const double w = h[6] * p.x + h[7] * p.y + h[8];
    // The input point (x/w, y/w) maps forward with w' = 1/w: it must be on the image's side.
    if (!(w * side > 1e-12)) return {kOutsideCoordinate, kOutsideCoordinate};
    return {x / w, y / w};
  };
}

PointMap resize_map(int in_width, int in_height, int out_width, int out_height) {
  if (in_width <= 0 || in_height <= 0 || out_width <= 0 || out_height <= 0)
    throw std::invalid_argument("resize: sizes must be positive");
  const double sx = double(in_width) / out_width, sy = double(in_height) / out_height;
  return [sx, sy](Point2 p) -> Point2 { return {(p.x + 0.5) * sx - 0.5, (p.y + 0.5) * sy - 0.5}; };
}

CoordMap sample_map(int out_width, int out_height, const PointMap& f) {
  if (out_width <= 0 || out_height <= 0)
    throw std::invalid_argument("output size must be positive, got " + std::to_string(out_width) +
                                "x" + std::to_string(out_height));
  if ((long long)out_width * out_height > kMaxMapPixels)
    throw std::invalid_argument("output size " + std::to_string(out_width) + "x" +
                                std::to_string(out_height) + " is too large");
  CoordMap m;
  m.width = out_width;
  m.height = out_height;
  m.x.resize(std::size_t(out_width) * out_height);
  m.y.resize(m.x.size());
  for (int j = 0; j < out_height; ++j)
    for (int i = 0; i < out_width; ++i) {
      const Point2 p = f({double(i), double(j)});
      m.x[std::size_t(j) * out_width + i] = p.x;
      m.y[std::size_t(j) * out_width + i] = p.y;
    }
  validate_map(m);
  return m;
}

void validate_map(const CoordMap& m) {
  if (m.width <= 0 || m.height <= 0) throw std::invalid_argument("map size must be positive");
  const std::size_t n = std::size_t(m.width) * m.height;
  if (m.x.size() != n || m.y.size() != n)
    throw std::invalid_argument("map has " + std::to_string(m.x.size()) + " x and " +
                                std::to_string(m.y.size()) + " y entries for " +
                                std::to_string(m.width) + "x" + std::to_string(m.height));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(m.x[i]) || !std::isfinite(m.y[i]))
      throw std::invalid_argument("map coordinate of output pixel (" + std::to_string(i % m.width) +
                                  ", " + std::to_string(i / m.width) + ") is not finite");
  }
}

}  // namespace rt_resample
