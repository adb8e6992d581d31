#include "qi_design/admissibility.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace qi_design {
namespace {

// Maximum of f on [a, b] by a grid of step h refined by golden section around each grid maximum.
double refined_max(const std::function<double(double)>& f, double a, double b, double h,
                   double* argmax) {
  const int n = std::max(2, static_cast<int>(std::ceil((b - a) / h)));
  std::vector<double> v(n + 1);
  for (int i = 0; i <= n; ++i) v[i] = f(a + (b - a) * i / n);
  double best = v[0], best_x = a;
  if (v[n] > best) best = v[n], best_x = b;
  const double gr = 0.5 * (std::sqrt(5.0) - 1);
  for (int i = 1; i < n; ++i) {
    if (!(v[i] >= v[i - 1] && v[i] >= v[i + 1])) continue;
    double lo = a + (b - a) * (i - 1) / n, hi = a + (b - a) * (i + 1) / n;
    double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    for (int it = 0; it < 60 && hi - lo > 1e-13; ++it) {
      if (f1 < f2) lo = x1, x1 = x2, f1 = f2, x2 = lo + gr * (hi - lo), f2 = f(x2);
      else hi = x2, x2 = x1, f2 = f1, x1 = hi - gr * (hi - lo), f1 = f(x1);
    }
    const double m = std::max({v[i], f1, f2});
    if (m > best) best = m, best_x = f1 > f2 ? x1 : x2;
  }
  if (argmax) *argmax = best_x;
  return best;
}

}  // namespace

double prefilter_minimum(const Eigen::VectorXd& taps) {
  if (taps.size() == 0) return 1;
  const int m = static_cast<int>(taps.size() / 2);
  auto neg = [&](double w) {
    double v = taps[m];
    for (int k = 1; k <= m; ++k) v += 2 * taps[m + k] * std::cos(2 * M_PI * k * w);
    return -v;
  };
  return -refined_max(neg, 0, 0.5, 1.0 / 4096, nullptr);
}

Admissibility check_admissibility(const QuasiInterpolator& k) {
  const ErrorKernel ek(k);
  Admissibility a;
  a.min_prefilter = std::min(prefilter_minimum(k.ifir), k.ifir.size() ? 1e300 : 1.0);
  if (k.fir.size() > 1) a.min_prefilter = std::min(a.min_prefilter, prefilter_minimum(k.fir));
  a.stable = a.min_prefilter > 0;
  a.tests_aliasing = k.degree >= 2;
  if (!a.stable) return a;
  auto qabs = [&](double w) { return static_cast<double>(std::fabs(ek.q_hat(w))); };
  a.max_q = refined_max(qabs, 0, 0.5, 1.0 / 4096, nullptr);
  auto qi = [&](double w) { return static_cast<double>(ek.phi_qi_hat(w)); };
  a.max_in_band = refined_max(qi, 0, 0.5, 1.0 / 4096, &a.argmax_in_band);
  a.overshoot_margin = kOvershootLimit - a.max_in_band;

  const auto& J = ek.jump_norms();
  auto bound = [&](double w) {
    double s = 0;
    for (size_t d = 0; d < J.size(); ++d) s += J[d] / std::pow(2 * M_PI * w, d + 1.0);
    return a.max_q * s;
  };
  double wc = 1;
  while (wc < 4096 && bound(wc) > 0.5 * kAliasingLimit) wc *= 2;
  a.out_band_checked_to = wc;
  a.tail_bound = bound(wc);
  auto qi_abs = [&](double w) { return std::fabs(qi(w)); };
  // Piecewise so the grid stays fine where phi^ is large and cheap where it is not.
  a.max_out_band = refined_max(qi_abs, kAliasingFrom, std::min(wc, 8.0), 1.0 / 1024, &a.argmax_out_band);
  for (double lo = 8; lo < wc; lo *= 2) {
    double arg;
    const double m = refined_max(qi_abs, lo, std::min(2 * lo, wc), 1.0 / 256, &arg);
    if (m > a.max_out_band) a.max_out_band = m, a.argmax_out_band = arg;
  }
  a.aliasing_margin = kAliasingLimit - std::max(a.max_out_band, a.tail_bound);
  a.admissible = a.overshoot_margin >= 0 && (!a.tests_aliasing || a.aliasing_margin >= 0);
  return a;
}

}  // namespace qi_design
