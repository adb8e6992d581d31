// Worst-case gain of one resampling step (thesis section 3.5.1): resampling at offset tau maps
// the coefficients' spectrum through H_tau(w) = q^(w) sum_k phi(tau + k) e^{2 pi i w k}, so
//   shift_gain = sup_{tau in [0,1), w in [0,1/2]} |H_tau(w)|.
// Grid (tau step 1/256, w step 1/256) then Nelder-Mead-free coordinate refinement around the best
// grid point; tau is restricted to the half-open unit interval (phi's pieces are half open).
#pragma once

#include "qi_design/quasi_interpolator.h"

namespace qi_design {

struct ShiftGain {
  double gain = 0;
  double tau = 0;
  double w = 0;
};

ShiftGain shift_gain(const QuasiInterpolator& k);
double shift_response(const QuasiInterpolator& k, double tau, double w);  // |H_tau(w)|

}  // namespace qi_design
