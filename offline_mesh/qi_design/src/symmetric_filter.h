// Symmetric filters as qi_design stores them (odd tap vectors, taps[m + k] = taps[m - k]), by
// their half c_0..c_m, and their frequency response c_0 + 2 sum_k c_k cos(2 pi k w); internal,
// in double (shift_response, the search) or long double (error_kernel).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace qi_design::filter {

template <typename T>
constexpr T kPi = T(3.141592653589793238462643383279502884L);

// c_0..c_m of the taps (c_k = taps[m + k]); {1} for no taps (the identity).
template <typename T>
std::vector<T> half_taps(const Eigen::VectorXd& taps) {
  if (taps.size() == 0) return {T(1)};
  const int m = static_cast<int>(taps.size() / 2);
  std::vector<T> h(static_cast<std::size_t>(m) + 1);
  for (int k = 0; k <= m; ++k) h[static_cast<std::size_t>(k)] = taps[m + k];
  return h;
}

// The odd tap vector t_{-n}..t_n of unit sum from x[offset], ..., x[offset + n - 1] = t_1..t_n
// (t_0 = 1 - 2 sum t_k): how the searches hold a symmetric filter as unknowns.
inline Eigen::VectorXd full_taps(const Eigen::VectorXd& x, int offset, int half) {
  Eigen::VectorXd t(2 * half + 1);
  double sum = 0;
  for (int k = 1; k <= half; ++k) t[half + k] = t[half - k] = x[offset + k - 1], sum += x[offset + k - 1];
  t[half] = 1 - 2 * sum;
  return t;
}

// c_0 + 2 sum_{k >= 1} c_k cos(2 pi k w).
template <typename T>
T cosine_sum(const std::vector<T>& c, T w) {
  T v = c[0];
  for (std::size_t k = 1; k < c.size(); ++k) v += 2 * c[k] * std::cos(2 * kPi<T> * static_cast<T>(k) * w);
  return v;
}

}  // namespace qi_design::filter
