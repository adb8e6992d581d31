#include "qi_design/fixed_point_weights.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace qi_design {

std::vector<double> tap_weights(const QuasiInterpolator& k, int phases) {
  const int W = k.support, N = k.degree;
  std::vector<double> w(static_cast<size_t>(phases) * W);
  for (int p = 0; p < phases; ++p) {
    const double s = static_cast<double>(p) / phases;
    for (int t = 0; t < W; ++t) {
      const int j = W - 1 - t;
      double v = 0;
      for (int i = N; i >= 0; --i) v = v * s + k.pieces[j * (N + 1) + i];
      w[static_cast<size_t>(p) * W + t] = v;
    }
  }
  return w;
}

std::vector<int> round_row_largest_remainder(const std::vector<double>& scaled, long total) {
  const int n = static_cast<int>(scaled.size());
  std::vector<int> r(n);
  std::vector<double> frac(n);
  long sum = 0;
  for (int i = 0; i < n; ++i) {
    const double f = std::floor(scaled[i]);
    r[i] = static_cast<int>(f);
    frac[i] = scaled[i] - f;
    sum += r[i];
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  long missing = total - sum;
  if (missing >= 0) {
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return frac[a] > frac[b]; });
    for (long i = 0; i < missing; ++i) ++r[order[i % n]];
  } else {
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return frac[a] < frac[b]; });
    for (long i = 0; i < -missing; ++i) --r[order[i % n]];
  }
  return r;
}

std::vector<int16_t> fixed_point_weights(const QuasiInterpolator& k, int phases, int scale_bits) {
  const int W = k.support;
  const std::vector<double> w = tap_weights(k, phases);
  std::vector<int16_t> q(w.size());
  const double scale = std::ldexp(1.0, scale_bits);
  for (int p = 0; p < phases; ++p) {
    std::vector<double> row(W);
    for (int t = 0; t < W; ++t) row[t] = w[static_cast<size_t>(p) * W + t] * scale;
    const std::vector<int> r = round_row_largest_remainder(row, 1L << scale_bits);
    for (int t = 0; t < W; ++t) {
      if (r[t] < INT16_MIN || r[t] > INT16_MAX)
        throw std::range_error(k.name + ": fixed-point weight does not fit int16");
      q[static_cast<size_t>(p) * W + t] = static_cast<int16_t>(r[t]);
    }
  }
  return q;
}

}  // namespace qi_design
