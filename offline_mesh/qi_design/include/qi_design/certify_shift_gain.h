// A proof that one resampling step never amplifies by more than `limit`:
//   sup_{u in [0,1], w in [0,1/2]} |H(u, w)| <= limit   (shift_response.h)
// by branch and bound on rectangles of the (u, w) square. For a cell with centre c and
// half-widths (r_u, r_w), the mean value theorem gives
//   |H| <= |H(c)| + r_u sup|dH/du| + r_w sup|dH/dw|,
//   sup|dH/du| <= Q sum_j max|p_j'|,   sup|dH/dw| <= Q' sum_j max|p_j| + 2 pi Q sum_j |j - (W-1)/2| max|p_j|,
// with Q, Q' rigorous bounds of |q^| and |q^'| on the cell's band (ShiftResponse::q_bounds). A cell
// whose bound exceeds the limit is halved along the dimension that contributes more, until the
// bound holds on every cell (proved), a centre exceeds the limit (disproved), or the cell
// budget runs out (undecided). Rounding: values are computed in double (relative error ~1e-15);
// 1e-12 is added to every bound.
#pragma once

#include <string>

#include "qi_design/quasi_interpolator.h"

namespace qi_design {

struct ShiftGainCertificate {
  enum class Verdict { kProved, kViolated, kUndecided } verdict = Verdict::kUndecided;
  double limit = 0;
  double upper_bound = 0;  // proven bound on the sup (kProved: <= limit)
  double max_seen = 0;     // largest |H| evaluated (a lower bound of the sup)
  double tau_max = 0, w_max = 0;
  long cells = 0;          // cells evaluated
};

ShiftGainCertificate certify_shift_gain(const QuasiInterpolator& k, double limit, long max_cells = 20000000);

const char* verdict_name(ShiftGainCertificate::Verdict v);  // "proved", "violated", "undecided"

}  // namespace qi_design
