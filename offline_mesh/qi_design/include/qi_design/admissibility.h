// The admissibility conditions of thesis section 3.4 and the stability of the IFIR prefilter.
//   (3.23) overshoot: phi_qi^(w) <= 1.0025 for w in [-1/2, 1/2];
//   (3.24) aliasing:  |phi_qi^(w)| <= 0.025 for |w| >= 3/4 (tested for N >= 2 only, as the thesis
//          does: for N = 1 even this is too restrictive);
//   stability: e^(w) = e_0 + 2 sum e_k cos(2 pi k w) > 0 for every w (F(d) cannot see a pole
//          beyond d, so this is checked separately).
// How it is checked (all functions are even in w):
// - on [0, 1/2] and for e^ on [0, 1/2]: a grid of step 1/4096, then golden-section refinement
//   around every local extremum of the grid;
// - on [3/4, inf): the grid (step 1/1024) and refinement up to the cut-off w_c from which the
//   rigorous tail bound |phi_qi^(w)| <= max|q^| * sum_k J_k / (2 pi w)^(k+1) (J_k: summed
//   jumps of phi^(k) at the knots) is below half the limit; w_c is reported (capped at 4096,
//   beyond which the bound itself decides).
#pragma once

#include "qi_design/error_kernel.h"

namespace qi_design {

struct Admissibility {
  double max_in_band = 0;        // max of phi_qi^ on [0, 1/2]
  double argmax_in_band = 0;
  double max_out_band = 0;       // max of |phi_qi^| on [3/4, w_c]
  double argmax_out_band = 0;
  double out_band_checked_to = 0;  // w_c
  double tail_bound = 0;           // bound on |phi_qi^| beyond w_c
  double min_prefilter = 0;        // min of e^ (d^ too when there is a FIR part) over w
  double max_q = 0;                // max |q^|
  double overshoot_margin = 0;     // 1.0025 - max_in_band (>= 0 when (3.23) holds)
  double aliasing_margin = 0;      // 0.025 - max(max_out_band, tail_bound) (>= 0: (3.24) holds)
  bool stable = false;
  bool tests_aliasing = false;     // N >= 2
  bool admissible = false;
};

inline constexpr double kOvershootLimit = 1.0025;
inline constexpr double kAliasingLimit = 0.025;
inline constexpr double kAliasingFrom = 0.75;

Admissibility check_admissibility(const QuasiInterpolator& k);

// Minimum over w of e0 + 2 sum e_k cos(2 pi k w) (taps e_{-m}..e_m); 1 for an empty filter.
double prefilter_minimum(const Eigen::VectorXd& taps);

}  // namespace qi_design
