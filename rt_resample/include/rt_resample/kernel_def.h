// The contract between qi-design (offline, writes rt_resample/generated/qi_kernels.h) and the
// real-time core (reads it, does no design numerics of its own).
//
// A kernel is a quasi-interpolator f~(x) = sum_k c_k phi(x - k) with coefficients c = q * f, the
// digital prefilter q = FIR * IFIR^-1 applied to the samples f. Conventions (used everywhere):
// - phi is a piecewise polynomial of degree N with support [-W/2, W/2) made of W unit pieces.
//   In z = x + W/2, piece j is the polynomial on the half-open interval z in [j, j+1), written in
//   the local variable u = z - j in [0, 1), increasing powers:
//     phi(x) = sum_{i=0..N} pieces[j*(N+1) + i] * u^i,  j = floor(x + W/2), u = x + W/2 - j.
//   phi(x) = 0 outside [-W/2, W/2).
// - Taps at position x: k = k0 + t, t = 0..W-1, with k0 = floor(x - W/2) + 1 and phase
//   s = (x - W/2) - floor(x - W/2) in [0, 1); the weight of tap t is piece_{W-1-t}(s).
// - ifir holds e_{-m}..e_{m} (2m+1 symmetric taps summing to 1); q contains e^-1. Empty when
//   the kernel has no IFIR part. fir likewise, {1} when there is no FIR part.
// - Prefilter steady state (thesis §3.6: the rows of the banded LU of the IFIR matrix converge
//   to constants): e(z) = ifir_gain * A(z) A(1/z) with the minimum-phase A(z) = 1 + sum_i
//   ifir_causal[i] z^-(i+1), i = 0..m-1, all roots of A inside the unit circle. The runtime applies
//   e^-1 as a causal recursion with A, an anti-causal one with A, and a division by ifir_gain,
//   computing the first rows (the boundary) exactly.
// - Fixed point: weights_q[p * W + t] is the weight of tap t at phase s = p / phases, in Q(scale
//   bits) int16; every row sums exactly to 1 << scale_bits.
#pragma once

#include <cstdint>

namespace rt_resample {

struct KernelDef {
  const char* name;      // JSON name, e.g. "sacht-quadratic", "bspline3", "keys"
  int degree;            // N
  int support;           // W
  const double* pieces;  // W * (N + 1) numbers, see above
  int ifir_taps;         // 2m + 1, or 0 without IFIR
  const double* ifir;
  int fir_taps;          // 2r + 1 (1 when there is no FIR part)
  const double* fir;
  int order;             // approximation order L (polynomials of degree < L reproduced)
  double d;              // optimization bandwidth d of F(d) (0 for baselines not optimized)
  double F;              // F(d) of the kernel as the optimizer evaluates it
  bool admissible;       // (3.23)/(3.24) hold
  double shift_gain;     // sup_{tau, omega} |q^(omega) sum_k phi(tau + k) e^{2 pi i omega k}|
  const double* ifir_causal;  // m numbers (see above); nullptr when ifir_taps == 0
  double ifir_gain;           // see above; 1 when ifir_taps == 0
  int phases;                 // fixed-point phase count
  int scale_bits;             // Q format of weights_q
  const int16_t* weights_q;   // phases * W
};

}  // namespace rt_resample
