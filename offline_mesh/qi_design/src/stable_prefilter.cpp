#include "qi_design/stable_prefilter.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "qi_design/nelder_mead.h"
#include "qi_design/shift_gain.h"
#include "qi_design/shift_response.h"
#include "symmetric_filter.h"

namespace qi_design {

namespace {

constexpr int kFrequencies = 128;  // w = j / 256, j = 0..128
constexpr int kOffsets = 128;      // u = i / 128, i = 0..128
constexpr int kRounds = 12;

// c_0 + 2 sum_k c_k cos(2 pi w k) of symmetric taps c_{-n}..c_n.
double cosine_sum(const Eigen::VectorXd& t, double w) {
  const int n = static_cast<int>(t.size() / 2);
  double s = t[n];
  for (int k = 1; k <= n; ++k) s += 2 * t[n + k] * std::cos(2 * M_PI * w * k);
  return s;
}

}  // namespace

StablePrefilterFit fit_stable_prefilter(const QuasiInterpolator& k, int ifir_half, int fir_half, double cap,
                                        double w_max, double tolerance, double max_gain) {
  if (ifir_half < 1 || fir_half < 0) throw std::invalid_argument("fit_stable_prefilter: needs ifir_half >= 1, fir_half >= 0");
  if (!(cap > 1)) throw std::invalid_argument("fit_stable_prefilter: cap must exceed 1");
  QuasiInterpolator g = k;
  g.ifir.resize(0);
  g.fir = Eigen::VectorXd::Ones(1);
  const ShiftResponse p(g);
  std::vector<double> w(kFrequencies + 1), q_star(kFrequencies + 1), limit(kFrequencies + 1, 1.0);
  for (int j = 0; j <= kFrequencies; ++j) {
    w[j] = 0.5 * j / kFrequencies;
    double m = 0;
    for (int i = 0; i <= kOffsets; ++i) m = std::max(m, p.p_abs(double(i) / kOffsets, w[j]));
    q_star[j] = cap / m;
  }
  auto split = [&](const Eigen::VectorXd& x, Eigen::VectorXd* e, Eigen::VectorXd* d) {
    *e = filter::full_taps(x, 0, ifir_half);
    *d = fir_half > 0 ? filter::full_taps(x, ifir_half, fir_half) : Eigen::VectorXd::Ones(1);
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(ifir_half + fir_half);
  x[0] = 0.2;  // near the cubic B-spline's interpolation IFIR (1/6): e^ > 0 everywhere
  StablePrefilterFit out;
  for (int round = 0; round < kRounds; ++round) {
    auto misfit = [&](const Eigen::VectorXd& y) {
      Eigen::VectorXd e, d;
      split(y, &e, &d);
      double s = 0, excess = 0;
      for (int j = 0; j <= kFrequencies; ++j) {
        const double ev = cosine_sum(e, w[j]);
        if (!(ev > 1e-6)) return std::numeric_limits<double>::infinity();  // an unstable IFIR
        const double q = cosine_sum(d, w[j]) / ev, ratio = q / q_star[j];
        if (w[j] <= w_max) s += (1 - ratio) * (1 - ratio);
        if (ratio > limit[j]) excess += (ratio - limit[j]) * (ratio - limit[j]);
        if (ratio < 0) excess += ratio * ratio;
        if (max_gain > 0 && std::fabs(q) > max_gain) excess += (std::fabs(q) - max_gain) * (std::fabs(q) - max_gain);
      }
      return s + 1e6 * excess;
    };
    NelderMeadOptions nm;
    nm.initial_step = 0.02;
    nm.max_evaluations = 8000;
    nm.max_restarts = 3;
    x = nelder_mead(misfit, x, nm).x;
    split(x, &g.ifir, &g.fir);
    const ShiftGain sg = shift_gain(g);
    out.kernel = g;
    out.gain = sg.gain;
    double peak = 0;  // |q^| on the grid, against max_gain
    for (int j = 0; j <= kFrequencies; ++j) peak = std::max(peak, std::fabs(cosine_sum(g.fir, w[j]) / cosine_sum(g.ifir, w[j])));
    out.ok = sg.gain <= cap + tolerance && (max_gain <= 0 || peak <= max_gain * (1 + 1e-6));
    // A refit only helps the shift gain (lowering the ratio allowed around its arg max); a missed
    // max_gain is the fit's own penalty and does not change with another round.
    if (out.ok || sg.gain <= cap + tolerance) break;
    for (int j = 0; j <= kFrequencies; ++j)
      if (std::fabs(w[j] - sg.w) < 0.03) limit[j] *= cap / sg.gain;
  }
  return out;
}

}  // namespace qi_design
