#include "qi_design/shift_gain.h"

#include <cmath>

#include "qi_design/shift_response.h"

namespace qi_design {

double shift_response(const QuasiInterpolator& k, double tau, double w) {
  const ShiftResponse r(k);
  const double u = tau + 0.5 * k.support;
  return r(u - std::floor(u), w);
}

ShiftGain shift_gain(const QuasiInterpolator& k) {
  const ShiftResponse r(k);
  const ShiftGridMax g = shift_response_grid_max(r, 256, 128);
  double gain = g.gain, u = g.u, w = g.w;
  // Coordinate refinement with shrinking steps, staying in u in [0, 1], w in [0, 1/2].
  for (double h = 1.0 / 256; h > 1e-10; h *= 0.5) {
    bool moved = true;
    while (moved) {
      moved = false;
      const double cand[4][2] = {{u + h, w}, {u - h, w}, {u, w + h}, {u, w - h}};
      for (const auto& c : cand) {
        if (c[0] < 0 || c[0] > 1 || c[1] < 0 || c[1] > 0.5) continue;
        const double v = r(c[0], c[1]);
        if (v > gain) gain = v, u = c[0], w = c[1], moved = true;
      }
    }
  }
  return {gain, r.tau_of(u), w, u};
}

}  // namespace qi_design
