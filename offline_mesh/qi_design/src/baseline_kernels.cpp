#include "qi_design/baseline_kernels.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "polynomial.h"

namespace qi_design {
namespace {

using poly::Poly;

QuasiInterpolator from_pieces(std::string name, int N, int W, const std::vector<Poly>& pieces) {
  QuasiInterpolator k;
  k.name = std::move(name);
  k.degree = N;
  k.support = W;
  k.pieces = Eigen::VectorXd::Zero(W * (N + 1));
  for (int j = 0; j < W; ++j)
    for (int i = 0; i <= N && i < static_cast<int>(pieces[j].size()); ++i)
      k.pieces[j * (N + 1) + i] = static_cast<double>(pieces[j][i]);
  return k;
}

// Non-centred B-spline beta_nc^n on [0, n+1): piece j from the truncated-power formula.
std::vector<Poly> bspline_pieces(int n) {
  long double fact = 1;
  for (int i = 2; i <= n; ++i) fact *= i;
  std::vector<Poly> pieces(n + 1, Poly(n + 1, 0.0L));
  for (int j = 0; j <= n; ++j)
    for (int k = 0; k <= j; ++k) {
      Poly mono(n + 1, 0.0L);
      mono[n] = 1;
      const Poly p = poly::shift(mono, static_cast<long double>(j - k));  // (u + j - k)^n
      const long double c = ((k % 2) ? -1 : 1) * poly::binomial(n + 1, k) / fact;
      for (int i = 0; i <= n; ++i) pieces[j][i] += c * p[i];
    }
  return pieces;
}

// A symmetric kernel given as polynomials in t = |x| on the |x|-intervals [b_i, b_{i+1}).
// A piece straddling x = 0 must be even in t (then it is the same polynomial in x).
QuasiInterpolator from_even(std::string name, int N, int W, const std::vector<double>& breaks,
                            const std::vector<Poly>& in_abs) {
  std::vector<Poly> pieces(W);
  for (int j = 0; j < W; ++j) {
    const long double x0 = j - 0.5L * W;  // x at u = 0
    const long double mid = std::fabs(x0 + 0.5L);
    size_t iv = 0;
    while (iv + 1 < breaks.size() - 1 && mid >= breaks[iv + 1]) ++iv;
    const Poly& p = in_abs[iv];
    if (x0 >= 0) {
      pieces[j] = poly::shift(p, x0);  // t = u + x0
    } else if (x0 + 1 <= 0) {
      Poly reflected = p;  // t = -x = -(u + x0): p(-u - x0)
      for (size_t i = 1; i < reflected.size(); i += 2) reflected[i] = -reflected[i];
      pieces[j] = poly::shift(reflected, x0);  // q(u + x0) with q(y) = p(-y)
    } else {
      for (size_t i = 1; i < p.size(); i += 2)
        if (p[i] != 0) throw std::logic_error(name + ": straddling piece is not even");
      pieces[j] = poly::shift(p, x0);
    }
  }
  return from_pieces(std::move(name), N, W, pieces);
}

// The symmetric taps [e2 e1 e0 e1 e2] rescaled to sum exactly 1 (the printed 8 digits do not).
Eigen::VectorXd unit_sum_taps(double e0, double e1, double e2) {
  const double es = e0 + 2 * e1 + 2 * e2;
  Eigen::VectorXd t(5);
  t << e2 / es, e1 / es, e0 / es, e1 / es, e2 / es;
  return t;
}

}  // namespace

Eigen::VectorXd sampled_generator(const QuasiInterpolator& k) {
  std::vector<double> taps;
  const int m = (k.support - 1) / 2;  // |j| < W/2
  for (int j = -m; j <= m; ++j) taps.push_back(evaluate_generator(k, j));
  if (taps.size() == 1 && std::abs(taps[0] - 1) < 1e-15) return {};
  Eigen::VectorXd v(taps.size());
  double s = 0;
  for (size_t i = 0; i < taps.size(); ++i) s += taps[i];
  for (size_t i = 0; i < taps.size(); ++i) v[i] = taps[i] / s;  // exact sum 1 up to rounding
  return v;
}

QuasiInterpolator nearest_kernel() {
  QuasiInterpolator k = from_pieces("nearest", 0, 1, {Poly{1.0L}});
  return k;
}

QuasiInterpolator bspline_kernel(int n) {
  if (n < 0 || n > 7) throw std::invalid_argument("bspline degree must be in 0..7");
  QuasiInterpolator k = from_pieces("bspline" + std::to_string(n), n, n + 1, bspline_pieces(n));
  k.ifir = sampled_generator(k);
  return k;
}

QuasiInterpolator omoms_kernel(int n) {
  double a = 0, b = 0;
  if (n == 2) a = 1.0L / 60;
  else if (n == 3) a = 1.0L / 42;
  else if (n == 5) a = 1.0L / 33, b = 1.0L / 7920;
  else throw std::invalid_argument("omoms degree must be 2, 3 or 5");
  std::vector<Poly> p = bspline_pieces(n);
  for (Poly& piece : p) {
    const Poly d2 = poly::derivative(poly::derivative(piece));
    const Poly d4 = poly::derivative(poly::derivative(d2));
    piece = poly::add_scaled(poly::add_scaled(piece, d2, a), d4, b);
    piece.resize(n + 1, 0.0L);
  }
  QuasiInterpolator k = from_pieces("omoms" + std::to_string(n), n, n + 1, p);
  k.ifir = sampled_generator(k);
  return k;
}

QuasiInterpolator keys_kernel(double a) {
  return from_even("keys", 3, 4, {0, 1, 2},
                   {Poly{1, 0, -(a + 3), a + 2}, Poly{-4 * a, 8 * a, -5 * a, a}});
}

QuasiInterpolator mitchell_kernel(double B, double C) {
  return from_even("mitchell", 3, 4, {0, 1, 2},
                   {Poly{(6 - 2 * B) / 6, 0, (-18 + 12 * B + 6 * C) / 6, (12 - 9 * B - 6 * C) / 6},
                    Poly{(8 * B + 24 * C) / 6, (-12 * B - 48 * C) / 6, (6 * B + 30 * C) / 6,
                         (-B - 6 * C) / 6}});
}

QuasiInterpolator dodgson_kernel() {
  return from_even("dodgson", 2, 3, {0, 0.5, 1.5}, {Poly{1, 0, -2}, Poly{1.5L, -2.5L, 1}});
}

QuasiInterpolator schaum3_kernel() {
  return from_even("schaum3", 3, 4, {0, 1, 2},
                   {Poly{1, -0.5L, -1, 0.5L}, Poly{1, -11.0L / 6, 1, -1.0L / 6}});
}

QuasiInterpolator sacht_published_linear() {
  using P = PublishedLinear;
  // phi(x - 1) = b00 beta_nc^1(x) + c00 beta_nc^0(x) + c10 beta_nc^0(x - 1), z = x.
  const long double s = P::b00 + P::c00 + P::c10;  // integral of phi
  std::vector<Poly> pieces = {Poly{P::c00 / s, P::b00 / s}, Poly{(P::b00 + P::c10) / s, -P::b00 / s}};
  QuasiInterpolator k = from_pieces("sacht-published-linear", 1, 2, pieces);
  k.ifir = unit_sum_taps(P::e0, P::e1, P::e2);
  k.d = 0.5;
  return k;
}

QuasiInterpolator sacht_published_quadratic() {
  using P = PublishedQuadratic;
  // phi(x - 1.5) = b00 beta_nc^2(x) + b01 beta_nc^1(x) + b11 beta_nc^1(x - 1) + c00 beta_nc^0(x)
  //              + c10 beta_nc^0(x - 1) + c20 beta_nc^0(x - 2), z = x.
  const std::vector<Poly> b2 = bspline_pieces(2);
  std::vector<Poly> pieces(3, Poly(3, 0.0L));
  for (int j = 0; j < 3; ++j) pieces[j] = poly::add_scaled(pieces[j], b2[j], P::b00);
  pieces[0] = poly::add_scaled(pieces[0], Poly{0, 1}, P::b01);      // beta_nc^1 on [0, 1)
  pieces[1] = poly::add_scaled(pieces[1], Poly{1, -1}, P::b01);     // beta_nc^1 on [1, 2)
  pieces[1] = poly::add_scaled(pieces[1], Poly{0, 1}, P::b11);      // beta_nc^1(x - 1) on [1, 2)
  pieces[2] = poly::add_scaled(pieces[2], Poly{1, -1}, P::b11);     // ... on [2, 3)
  pieces[0][0] += P::c00;
  pieces[1][0] += P::c10;
  pieces[2][0] += P::c20;
  const long double s = P::b00 + P::b01 + P::b11 + P::c00 + P::c10 + P::c20;
  for (Poly& p : pieces)
    for (auto& c : p) c /= s;
  QuasiInterpolator k = from_pieces("sacht-published-quadratic", 2, 3, pieces);
  k.ifir = unit_sum_taps(P::e0, P::e1, P::e2);
  k.d = 0.34;
  return k;
}

}  // namespace qi_design
