// LinePlan (the exact banded LU of one line's IFIR system), the fixed-point formats derived from
// its gains, and GatherKernel (per-kernel weight tables).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rt_resample/engine/stages.h"
#include "rt_resample/kernels.h"
#include "rt_resample/reference.h"

namespace rt_resample {
namespace engine {

namespace {

int32_t to_q15(double v) { return int32_t(std::lround(v * 32768.0)); }

// Applies the plan to one line in double (FIR, forward, backward): what the float and fixed
// kernels approximate. Used here for the gains only.
void solve_line(const LinePlan& p, std::vector<double>& g, bool forward_only) {
  const int n = p.n, m = p.m;
  if (!p.fir.empty()) {
    const int r = int(p.fir.size()) / 2;
    std::vector<double> t(g);
    for (int i = 0; i < n; ++i) {
      double s = 0;
      for (int j = -r; j <= r; ++j) s += p.fir[r + j] * t[extend_index(i + j, n, p.mode)];
      g[i] = s;
    }
  }
  if (m == 0) return;
  for (int i = 0; i < n; ++i) {
    double s = g[i];
    for (int l = 1; l <= m && l <= i; ++l) s -= p.lower[std::size_t(i) * m + l - 1] * g[i - l];
    g[i] = s;
  }
  if (forward_only) return;
  for (int i = n - 1; i >= 0; --i) {
    double s = p.inv_diag[i] * g[i];
    for (int l = 1; l <= m && i + l < n; ++l) s -= p.upper[std::size_t(i) * m + l - 1] * g[i + l];
    g[i] = s;
  }
}

// max_i sum_j |M_ij| of the line operator M (the plan, or its FIR + forward part), from its
// columns. The inverse's impulse response falls below 1e-10 within settle_rows samples, so every
// row farther than settle_rows + the FIR's radius from both ends is the steady state's row to
// rounding, and the end rows depend only on their own end: a line longer than a few settling
// lengths is measured on a probe of that length (end rows included), which is exact to rounding.
// (Each column costs a solve of the whole probe: measuring a 1920-sample line itself made the
// gains most of a Resampler's preparation.)
double operator_gain(const KernelDef& kernel, const LinePlan& p, bool forward_only) {
  const int probe_length = std::max(64, 4 * (p.settle_rows + int(p.fir.size()) / 2) + 16);
  const int n = std::min(p.n, probe_length);
  const LinePlan probe = n == p.n ? p : LinePlan(kernel, n, p.mode);
  std::vector<double> rows(n, 0.0), col(n);
  for (int j = 0; j < n; ++j) {
    std::fill(col.begin(), col.end(), 0.0);
    col[j] = 1.0;
    solve_line(probe, col, forward_only);
    for (int i = 0; i < n; ++i) rows[i] += std::fabs(col[i]);
  }
  return *std::max_element(rows.begin(), rows.end());
}

}  // namespace

LinePlan::LinePlan(const KernelDef& kernel, int length, Border border_mode)
    : n(length), m(kernel.ifir_taps / 2),
      mode(border_mode == Border::kConstant ? Border::kHalfSymmetric : border_mode) {
  if (n < 1) throw std::invalid_argument("LinePlan: line length must be >= 1");
  if (!(kernel.fir_taps == 1 && kernel.fir[0] == 1.0)) fir.assign(kernel.fir, kernel.fir + kernel.fir_taps);
  if (m > 0) {
    // The exact banded LU of the line's system is the reference's (first and last rows exact,
    // the middle ones at the steady state); the engine only re-packs it for its arithmetic and
    // insists on a well-conditioned pivot, which the fixed-point headroom relies on.
    const rt_resample::reference::IfirLineSolver solver(kernel, n, mode);
    const std::vector<double>& L = solver.lower();
    const std::vector<double>& U = solver.upper();
    for (int i = 0; i < n; ++i) {
      const double pivot = U[std::size_t(i) * (m + 1)];
      if (!(std::fabs(pivot) > 1e-12) || !std::isfinite(pivot))
        throw std::invalid_argument(std::string("kernel '") + kernel.name +
                                    "': its IFIR system is singular for a line of " +
                                    std::to_string(n) + " samples");
    }
    lower = L;
    upper.assign(std::size_t(n) * m, 0.0);
    inv_diag.resize(n);
    for (int i = 0; i < n; ++i) {
      inv_diag[i] = 1.0 / U[std::size_t(i) * (m + 1)];
      for (int l = 1; l <= m; ++l)
        upper[std::size_t(i) * m + l - 1] = U[std::size_t(i) * (m + 1) + l] * inv_diag[i];
    }
  }
  if (m > 4) throw std::invalid_argument(std::string("kernel '") + kernel.name + "': IFIRs up to 9 taps are supported");
  if (m > 0) {
    // Impulse responses of the backward and the forward recursion with the middle row's (steady)
    // coefficients: the rows after which they stay below 1e-10.
    auto settle = [&](const double* c) {
      std::vector<double> x(400, 0.0);
      x[0] = 1;
      int last = 0;
      for (int k = 1; k < int(x.size()); ++k) {
        for (int l = 1; l <= m && l <= k; ++l) x[k] -= c[l - 1] * x[k - l];
        if (std::fabs(x[k]) >= 1e-10) last = k;
      }
      if (last >= int(x.size()) - 1)
        throw std::invalid_argument(std::string("kernel '") + kernel.name + "': its IFIR inverse decays too slowly");
      return last + 1;
    };
    settle_rows = settle(&upper[std::size_t(n / 2) * m]);
    lead_rows = settle(&lower[std::size_t(n / 2) * m]);
  }
  auto to_f = [](const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); };
  auto to_q = [](const std::vector<double>& v) {
    std::vector<int32_t> q(v.size());
    std::transform(v.begin(), v.end(), q.begin(), to_q15);
    return q;
  };
  lower_f = to_f(lower), upper_f = to_f(upper), inv_diag_f = to_f(inv_diag), fir_f = to_f(fir);
  lower_q = to_q(lower), upper_q = to_q(upper), inv_diag_q = to_q(inv_diag), fir_q = to_q(fir);
  forward_gain = operator_gain(kernel, *this, true);
  double fir_gain = 0;
  for (double t : fir) fir_gain += std::fabs(t);
  forward_gain = std::max(forward_gain, fir_gain);
  line_gain = operator_gain(kernel, *this, false);
}

FixedFormat fixed_format_for(const LinePlan& rows, const LinePlan& cols, int scale_bits) {
  auto max_coef = [](const LinePlan& p) {
    double c = 0;
    for (double v : p.lower) c = std::max(c, std::fabs(v));
    for (double v : p.upper) c = std::max(c, std::fabs(v));
    for (double v : p.inv_diag) c = std::max(c, std::fabs(v));
    for (double v : p.fir) c = std::max(c, std::fabs(v));
    return c;
  };
  // The exact 32-bit product (see prefilter.cpp: mul_q15) needs |coefficient| < 4 and
  // |value| < 2^27.
  if (std::max(max_coef(rows), max_coef(cols)) >= 3.99)
    throw std::invalid_argument("fixed point: the kernel's prefilter has a coefficient >= 4 "
                                "(use the float path)");
  FixedFormat q;
  q.scale_bits = scale_bits;
  // Every intermediate of the four passes, for input samples in [0, 255].
  const double worst = 255.0 * std::max({rows.forward_gain, rows.line_gain,
                                         rows.line_gain * cols.forward_gain,
                                         rows.line_gain * cols.line_gain});
  q.work_bits = std::min(16, int(std::floor(27.0 - std::log2(worst * 1.001))));
  // A row of the 2D filter sums to 1, so a coefficient lies in 255 * [(1 - g) / 2, (1 + g) / 2].
  q.coeff_bound = 255.0 * (1.0 + rows.line_gain * cols.line_gain) / 2.0;
  q.coeff_bits = std::min(q.work_bits, int(std::floor(std::log2(32767.0 / (q.coeff_bound * 1.001)))));
  if (q.work_bits < 4 || q.coeff_bits < 0)
    throw std::invalid_argument("fixed point: the kernel's prefilter gain leaves no headroom "
                                "(use the float path)");
  return q;
}

GatherKernel::GatherKernel(const KernelDef& kernel)
    : support(kernel.support), degree(kernel.degree),
      scale_bits(kernel.weights_q ? kernel.scale_bits : 14) {
  const int W = support, N = degree;
  if (W < 1 || W > 16 || N < 0) throw std::invalid_argument("GatherKernel: unsupported kernel size");
  if (scale_bits < 1 || scale_bits > 14)
    throw std::invalid_argument("GatherKernel: weights_q scale_bits must be 1..14");
  pieces.assign(kernel.pieces, kernel.pieces + W * (N + 1));
  constexpr int P = StaticMap::kPhases;
  std::vector<int32_t> w(std::size_t(P) * W);
  const bool own_table = kernel.weights_q && kernel.phases == P;
  for (int p = 0; p < P; ++p) {
    if (own_table) {
      for (int t = 0; t < W; ++t) w[p * W + t] = kernel.weights_q[p * W + t];
      continue;
    }
    // No table at 256 phases: round the exact weights, then give the rounding residue to the
    // largest weight so the row sums to 1 << scale_bits, as qi-design's tables do.
    const double s = double(p) / P;
    int32_t sum = 0, big = 0;
    for (int t = 0; t < W; ++t) {
      const double* c = kernel.pieces + (W - 1 - t) * (N + 1);
      double v = 0;
      for (int i = N; i >= 0; --i) v = v * s + c[i];
      w[p * W + t] = int32_t(std::lround(v * (1 << scale_bits)));
      sum += w[p * W + t];
      if (std::abs(w[p * W + t]) > std::abs(w[p * W + big])) big = t;
    }
    w[p * W + big] += (1 << scale_bits) - sum;
  }
  single_q = w;
  const int K = pairs();
  pair_q.assign(std::size_t(P) * K, 0);
  for (int p = 0; p < P; ++p) {
    for (int k = 0; k < K; ++k) {
      const int32_t lo = w[p * W + 2 * k];
      const int32_t hi = 2 * k + 1 < W ? w[p * W + 2 * k + 1] : 0;
      pair_q[p * K + k] = int32_t(uint32_t(uint16_t(int16_t(lo))) | (uint32_t(uint16_t(int16_t(hi))) << 16));
    }
  }
}

}  // namespace engine
}  // namespace rt_resample
