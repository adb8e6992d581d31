// Worst-case gain of one resampling step (thesis section 3.5.1): resampling at offset tau maps
// the coefficients' spectrum through H_tau(w) = q^(w) sum_k phi(tau + k) e^{2 pi i w k}, so
//   shift_gain = sup_{tau in [0,1), w in [0,1/2]} |H_tau(w)|.
// Evaluated as |q^(w)| |P(u, w)| in the piece coordinate u = frac(tau + W/2) (shift_response.h):
// a grid u = i/256 (i = 0..256, u = 1 is the left limit at the knot), w = j/256 (j = 0..128),
// then coordinate refinement with halving steps (to 1e-10) around the best grid point.
// certify_shift_gain.h proves a bound on the continuum.
#pragma once

#include "qi_design/quasi_interpolator.h"

namespace qi_design {

// The bound of the "-stable" kernels: one resampling step amplifies no frequency by more than
// 1 + 1e-3 at any shift (so n compounded steps by at most 1.001^n: 1.105 after 100).
inline constexpr double kStableShiftGain = 1.001;

struct ShiftGain {
  double gain = 0;
  double tau = 0;
  double w = 0;
  double u = 0;  // the piece coordinate of tau (shift_response.h); u = 1 is a knot's left limit
};

ShiftGain shift_gain(const QuasiInterpolator& k);
double shift_response(const QuasiInterpolator& k, double tau, double w);  // |H_tau(w)|, tau in [0, 1)

}  // namespace qi_design
