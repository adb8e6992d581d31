// A model of compounded resampling: the objective of the "-stable" kernels (issue #15), and a
// figure reported for every kernel.
//
// One resampling step at offset tau multiplies frequency w by H_tau(w) (shift_response.h);
// G_tau(w) = H_tau(w) e^{-2 pi i w tau} is that step's error factor. Over uniform offsets the mean
// of G is the quasi-interpolator's transform r(w) = phi_qi^(w) = q^(w) phi^(w) (the coherent
// part) and the mean of |G|^2 is t(w) = sum_k |phi_qi^(w + k)|^2 (Poisson), so t - r^2 is
// scattered into aliases (the second term of (3.31)). In 2-D, for a separable kernel,
// R(w) = r(w_x) r(w_y), T(w) = t(w_x) t(w_y). Two ways of compounding n steps, both in the
// issue's experiments:
//  - rotations by 2 pi / n about the image centre (rt-quality's rot30x12 is n = 30): the offsets
//    are spread across the image at every step and frequency w is turned to w_s at step s; the
//    coherent part is multiplied n times and n scatterings add up:
//      rot(w) = (1 - prod_{s<n} R(w_s))^2 + beta sum_{s<n} (T - R^2)(w_s);
//  - translations of the whole image by independent uniform offsets, returning to the start
//    (Fig. 3.12, trans40): exactly E|prod G - 1|^2 = T^n - 2 R^n + 1.
// For an isotropic image spectrum |f^(w)|^2 ~ |w|^-p,
//   C_n = integral_{|w| <= 1/2} |w|^-p [ rot(w) + gamma (T^n - 2 R^n + 1) ] dw,
// reported as -10 log10 C_n (dB; higher is better). p = 2.5, beta = 0.2 and gamma = 1 are
// chosen by fitting, not derived (the rotation's scattered energy is attenuated by the later
// steps, which the model does not follow): docs/qi_design.md ("The compounding model") has the
// fit against rt-quality's PSNR and what each part changed in the optimum.
//
// Numerics: r and t are tabulated on [0, 1/2] (1025 points, linear interpolation), the
// integral is a polar midpoint rule (64 radii; the rotation part is 2 pi / n-periodic in the
// angle, so the 120 angles of a full turn are taken over one period: 4 for n = 30; the
// translation part is even in w_x and w_y: 30 angles over a quarter turn).
#pragma once

#include "qi_design/error_kernel.h"

namespace qi_design {

struct CompoundingModel {
  int steps = 30;                              // n
  double spectrum_exponent = 2.5;              // p
  double scatter_weight = 0.2;                 // beta
  double translation_weight = 1;               // gamma (0: rotations only)
  int radii = 64, angles = 120, table = 1025;  // angles over the full turn
};

double compounding_error(const ErrorKernel& ek, const CompoundingModel& m = {});
// -10 log10 of it.
double compounding_error_db(const ErrorKernel& ek, const CompoundingModel& m = {});

}  // namespace qi_design
