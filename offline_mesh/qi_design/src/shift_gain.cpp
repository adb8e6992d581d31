#include "qi_design/shift_gain.h"

#include <cmath>
#include <complex>

#include "qi_design/error_kernel.h"

namespace qi_design {

namespace {
double response(const QuasiInterpolator& k, const ErrorKernel& ek, double tau, double w) {
  std::complex<double> s = 0;
  const int lo = static_cast<int>(std::floor(-0.5 * k.support - tau)) - 1;
  const int hi = static_cast<int>(std::ceil(0.5 * k.support - tau)) + 1;
  for (int j = lo; j <= hi; ++j)
    s += evaluate_generator(k, tau + j) * std::polar(1.0, 2 * M_PI * w * j);
  return std::abs(s) * std::fabs(static_cast<double>(ek.q_hat(w)));
}
}  // namespace

double shift_response(const QuasiInterpolator& k, double tau, double w) {
  return response(k, ErrorKernel(k), tau, w);
}

ShiftGain shift_gain(const QuasiInterpolator& k) {
  const ErrorKernel ek(k);
  ShiftGain best;
  const int n = 256;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= n / 2; ++j) {
      const double tau = static_cast<double>(i) / n, w = static_cast<double>(j) / n;
      const double g = response(k, ek, tau, w);
      if (g > best.gain) best = {g, tau, w};
    }
  // Coordinate refinement with shrinking steps, staying in tau in [0, 1), w in [0, 1/2].
  for (double h = 1.0 / n; h > 1e-10; h *= 0.5) {
    bool moved = true;
    while (moved) {
      moved = false;
      const double cand[4][2] = {{best.tau + h, best.w}, {best.tau - h, best.w},
                                 {best.tau, best.w + h}, {best.tau, best.w - h}};
      for (const auto& c : cand) {
        if (c[0] < 0 || c[0] >= 1 || c[1] < 0 || c[1] > 0.5) continue;
        const double g = response(k, ek, c[0], c[1]);
        if (g > best.gain) best = {g, c[0], c[1]}, moved = true;
      }
    }
  }
  return best;
}

}  // namespace qi_design
