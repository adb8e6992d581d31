// The largest prefilter a generator allows under the stability bound (thesis section 3.5.1).
//
// For a generator phi, |H_tau(w)| = |q^(w)| |P(u, w)| (shift_response.h), so at each frequency the
// largest prefilter gain that keeps max_tau |H_tau(w)| <= cap is
//   q*(w) = cap / max_u |P(u, w)|,
// and every stable kernel with this generator has |q^| <= q* at every w. Compounding multiplies
// the coherent response q^ phi^ once per step, so a shortfall of 0.3 % of q* in the band is
// 0.91x after 30 steps: the prefilter must follow q* closely where the image has its energy.
// fit_stable_prefilter returns the IFIR-FIR prefilter q^ = d^ / e^ of the given widths that is
// closest to q* in relative least squares on [0, w_max] subject to q^ <= q* on a 1/256 grid of
// [0, 1/2], then, where shift_gain() (256 x 128 grid plus refinement) still exceeds cap, lowers the
// allowed ratio around its arg max and refits (at most 12 rounds).
//
// Measured (docs/qi_design.md, "Stage 3", rot30x12 on the bench's images): for the unconstrained
// cubic's generator the best width-5 IFIR alone stays 0.1-0.4 % under q* at w = 0.1-0.3, a 25-tap
// FIR 0.05 %; for a generator tuned with that FIR, the IFIR alone loses 2.0 dB against it and the
// IFIR with a width-5 FIR part 0.3 dB, at a fifth of the FIR's taps.
#pragma once

#include "qi_design/quasi_interpolator.h"

namespace qi_design {

struct StablePrefilterFit {
  QuasiInterpolator kernel;  // the input's generator with the fitted ifir and fir
  double gain = 0;           // shift_gain(kernel).gain
  bool ok = false;           // gain <= cap + tolerance
};

// k's pieces are used, its taps ignored. ifir_half m >= 1 (taps e_{-m}..e_m), fir_half r >= 0;
// cap > 1 (the search uses kStableShiftGain - 5e-4), tolerance on the refined gain. max_gain
// bounds |q^| at every frequency as well (0: no bound): the engine's fixed-point prefilter works
// with floor(27 - log2(255 g^2)) fractional bits for a line gain g (and stores coefficients in int16
// with floor(log2(32767 / (127.5 (1 + g^2)))) of them), so above g = 8.01 it loses a working bit
// (a stable cubic at g = 8.66: recursion error 0.066 of a level against the quartic's 0.023 at
// g = 8).
StablePrefilterFit fit_stable_prefilter(const QuasiInterpolator& k, int ifir_half, int fir_half, double cap,
                                        double w_max = 0.45, double tolerance = 1e-4, double max_gain = 0);

}  // namespace qi_design
