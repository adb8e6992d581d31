// The spectral quantities of a quasi-interpolator and its error kernel (thesis (3.31)):
//   E(w) = 1 - 2 q^(w) phi^(w) + q^(w)^2 a^_phi(w),
// with a^_phi the DTFT of the sampled autocorrelation a_phi(k) = integral phi(x) phi(x - k) dx
// (finitely many k: no truncated infinite sum) and q^ = d^ / e^ (FIR over IFIR).
//
// Numerical stability. E(w) = O(w^2) is a difference of O(1) terms, so E(w)/w^2 evaluated as
// written loses all digits near 0 (the thesis used 20-digit arithmetic). Here it is rewritten as
//   E(w) = [ (e^ - d^ phi^)^2 + d^^2 (a^ - phi^^2) ] / e^^2,
// where both brackets vanish at 0 *structurally* (sum e = sum d = integral phi = 1 and the
// partition of unity give e^ - d^ phi^ = O(w^2), a^ - phi^^2 = O(w^2)). For |w| >= series_limit
// the brackets are evaluated in long double (relative error ~1e-19 / w^2 < 1e-16); below it,
// g1 = (e^ - d^ phi^)/w^2 and g2 = (a^ - phi^^2)/w^2 come from their exact Taylor series in w^2
// (from the moments of phi and the taps), so E(w)/w^2 has full accuracy down to w = 0.
// phi^ itself is evaluated in closed form from the jumps of phi's derivatives at the knots:
//   phi^(w) = sum_k sum_knots J_k(x) exp(-2 pi i w x) / (2 pi i w)^(k+1).
#pragma once

#include <vector>

#include "qi_design/quasi_interpolator.h"

namespace qi_design {

class ErrorKernel {
 public:
  static constexpr long double kSeriesLimit = 0.0625L;
  static constexpr int kSeriesTerms = 20;  // terms in w^2 (truncation error < 1e-30 for W <= 8)

  explicit ErrorKernel(const QuasiInterpolator& k);

  long double phi_hat(long double w) const;     // generator
  long double e_hat(long double w) const;       // IFIR denominator (1 without IFIR)
  long double d_hat(long double w) const;       // FIR numerator
  long double q_hat(long double w) const { return d_hat(w) / e_hat(w); }
  long double phi_qi_hat(long double w) const { return q_hat(w) * phi_hat(w); }
  long double a_hat(long double w) const;       // DTFT of the sampled autocorrelation
  long double E(long double w) const;
  long double E_over_w2(long double w) const;   // E(w)/w^2, stable at 0 (value at 0 = limit)

  // E(w)/w^2 from phi^(w) and cos(2 pi k w), k = 1..kMaxCos, supplied by the caller (the
  // objective's precomputed quadrature nodes); below kSeriesLimit phi_hat_w is not used.
  static constexpr int kMaxCos = 8;
  long double E_over_w2_given(long double w, long double phi_hat_w, const long double* cos_k) const;
  const std::vector<long double>& pieces() const { return pieces_; }

  // Taylor coefficients of E in powers of w^2: E(w) = sum_k E_series[k] w^(2k) (E_series[0] = 0
  // structurally and set so). E_series[L] is the squared asymptotic constant (2.70).
  const std::vector<long double>& E_series() const { return e_series_; }

  // Sum over knots of |jump of phi^(k)|, k = 0..N: |phi^(w)| <= sum_k J_k / (2 pi |w|)^(k+1).
  const std::vector<long double>& jump_norms() const { return jump_norms_; }
  // a_phi(k), k = 0..W-1 and the raw moments integral x^n phi(x) dx, n = 0..2*kSeriesTerms.
  const std::vector<long double>& autocorrelation() const { return autocorr_; }
  const std::vector<long double>& moments() const { return moments_; }
  // Bracket values g1 = (e^ - d^ phi^)/w^2, g2 = (a^ - phi^^2)/w^2 (used by tests).
  void brackets(long double w, long double* g1, long double* g2) const;

 private:
  long double combine(long double w, long double g1, long double g2, long double e, long double d) const;
  int N_, W_;
  std::vector<long double> pieces_;
  std::vector<long double> jumps_;  // (N+1) x (W+1): jumps_[k * (W+1) + j] at x_j = j - W/2
  std::vector<long double> jump_norms_;
  std::vector<long double> autocorr_;
  std::vector<long double> moments_;
  std::vector<long double> e_half_, d_half_;  // e_0..e_m, d_0..d_r
  std::vector<long double> g1_series_, g2_series_, e_series_;
};

// Series helpers shared with the tests: Taylor coefficients in s = w^2 of
// c_0 + 2 sum_{k>=1} c_k cos(2 pi k w).
std::vector<long double> cosine_sum_series(const std::vector<long double>& half_taps, int terms);

}  // namespace qi_design
