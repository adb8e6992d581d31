// The response of one resampling step at a sub-sample offset (thesis section 3.5.1), evaluated
// fast enough to sit inside the optimizer's objective.
//
// Resampling the coefficients c at x = k + tau applies, in the frequency domain,
//   H_tau(w) = q^(w) sum_k phi(tau + k) e^{2 pi i w k}.
// With u = frac(tau + W/2) every phi(tau + k) is a value of one piece at u (piece j at u lies at
// x = j + u - W/2), so up to a unit-modulus phase
//   |H_tau(w)| = |q^(w)| |P(u, w)|,   P(u, w) = sum_{j=0}^{W-1} p_j(u) e^{2 pi i w j},
// and the sup over tau in [0, 1) is the sup over u in [0, 1] (u -> 1 is the left limit at a
// knot: the pieces are half open, the supremum is not). |H| is even and 1-periodic in w, so
// w in [0, 1/2] suffices.
#pragma once

#include <complex>
#include <vector>

#include "qi_design/quasi_interpolator.h"

namespace qi_design {

class ShiftResponse {
 public:
  explicit ShiftResponse(const QuasiInterpolator& k);

  // |H| at (u, w); u in [0, 1], w in [0, 1/2].
  double operator()(double u, double w) const;
  // |q^(w)| and |P(u, w)| separately.
  double q_abs(double w) const;
  double p_abs(double u, double w) const;
  // p_0(u)..p_{W-1}(u) into out[0..W-1].
  void piece_values(double u, double* out) const;
  // The offset tau in [0, 1) of a piece coordinate u (u = 1 maps to the knot's tau).
  double tau_of(double u) const;

  // Rigorous bounds used by certify_shift_gain: on the band [w - r, w + r] (clipped to
  // [0, 1/2]), upper bounds of |q^| and |dq^/dw|; +inf when the IFIR's e^ cannot be bounded away
  // from 0 on the band.
  void q_bounds(double w, double r, double* q_max, double* dq_max) const;
  // The centred response H_c(u, w) = q^(w) sum_j p_j(u) e^{2 pi i w (j - (W-1)/2)} (|H_c| = |H|)
  // and its partial derivatives, at a point.
  void centred_with_gradient(double u, double w, std::complex<double>* h, std::complex<double>* h_u,
                             std::complex<double>* h_w) const;
  // Rigorous bounds of |d2H_c/du2|, |d2H_c/du dw|, |d2H_c/dw2| on the cell's band [w - r, w + r]
  // (u anywhere in [0, 1]); +inf when e^ cannot be bounded away from 0 there.
  void second_derivative_bounds(double w, double r, double* m_uu, double* m_uw, double* m_ww) const;
  int support() const { return W_; }

 private:
  int N_, W_;
  std::vector<double> pieces_;       // W x (N+1)
  std::vector<double> e_, d_;        // e_0..e_m, d_0..d_r (halves of the symmetric taps)
  // Bounds over u in [0, 1] from the coefficients' absolute values (max |sum c_i u^i| <= sum |c_i|),
  // summed over the pieces j, c = (W-1)/2: max|p_j|, max|p_j'|, |j-c| max|p_j|, max|p_j''|,
  // |j-c| max|p_j'|, (j-c)^2 max|p_j|.
  double p_sum_ = 0, dp_sum_ = 0, jp_sum_ = 0;
  double ddp_sum_ = 0, jdp_sum_ = 0, jjp_sum_ = 0;
  double e_abs2_ = 0, d_abs2_ = 0;   // bounds of |c^''|
  double e_abs1_ = 0, d_abs1_ = 0;   // sum_k 2 pi k |c_k| (doubled for k > 0): |c^'| bounds
  double d_abs0_ = 0;                // |d_0| + 2 sum |d_k|: |d^| bound
};

// max over the grid u = i / nu (i = 0..nu), w = j / (2 nw) (j = 0..nw) of |H|, and where.
struct ShiftGridMax {
  double gain = 0, u = 0, w = 0;
};
ShiftGridMax shift_response_grid_max(const ShiftResponse& r, int nu, int nw);

}  // namespace qi_design
