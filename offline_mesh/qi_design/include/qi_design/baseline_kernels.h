// The kernels qi-design compares against, in the piecewise convention of quasi_interpolator.h.
// Definitions (and where they come from):
// - nearest: beta^0 (box), no prefilter.
// - bspline(n): the centred B-spline beta^n with the cardinal-interpolation prefilter [beta^n]
//   (its integer samples), n = 1..7.
// - omoms(n): Blu, Thevenaz & Unser 2001 O-MOMS, beta^n + a D^2 beta^n + b D^4 beta^n with
//   (a, b) = (1/60, 0) for n = 2, (1/42, 0) for n = 3, (1/33, 1/7920) for n = 5, used as cardinal
//   interpolators (prefilter = their integer samples).
// - keys(a): Keys 1981 cubic convolution, no prefilter.
// - mitchell(B, C): Mitchell & Netravali 1988 cubic, no prefilter.
// - dodgson: Dodgson 1997 interpolating quadratic, 1 - 2x^2 (|x| < 1/2), x^2 - 5/2|x| + 3/2
//   (1/2 <= |x| < 3/2), no prefilter.
// - schaum3: Schaum 1993 local Lagrangian cubic (4-point Lagrange interpolation), no prefilter.
// - sacht_published_linear / _quadratic: the thesis's section 3.8 tables, converted from Blu's
//   basis (3.10) to pieces; the 8-digit values are rescaled by at most 1e-7 so that
//   integral phi = 1 and sum e = 1 hold exactly (otherwise E(0) != 0 and F(d) diverges).
#pragma once

#include "qi_design/quasi_interpolator.h"

namespace qi_design {

QuasiInterpolator nearest_kernel();
QuasiInterpolator bspline_kernel(int n);
QuasiInterpolator omoms_kernel(int n);
QuasiInterpolator keys_kernel(double a);
QuasiInterpolator mitchell_kernel(double B, double C);
QuasiInterpolator dodgson_kernel();
QuasiInterpolator schaum3_kernel();
QuasiInterpolator sacht_published_linear();
QuasiInterpolator sacht_published_quadratic();

// The thesis's section 3.8 numbers, exactly as printed (for tests and reports).
struct PublishedLinear {
  static constexpr double b00 = 0.79076352, c00 = 0.10461824, c10 = 0.10461824;
  static constexpr double e0 = 0.77412669, e1 = 0.11566267, e2 = -0.00272602;
};
struct PublishedQuadratic {
  static constexpr double a01 = 0, b00 = 0.75627421, b01 = 0.11798097, b11 = 0.11798097;
  static constexpr double c00 = 0.01588197, c10 = -0.02400002, c20 = 0.01588197;
  static constexpr double e0 = 0.65314970, e1 = 0.17889730, e2 = -0.00547216;
};
// What survives of the truncated cubic table (NOTES.md).
struct PublishedCubic {
  static constexpr double a01 = 0.07922533, c00 = 0.001940114;
  static constexpr double e0 = 0.56528428, e2 = 0.00212228, e1 = (1 - e0 - 2 * e2) / 2;
};

// The integer samples phi(k), |k| < W/2, of a generator: the cardinal-interpolation IFIR [phi].
// Returns {} when that is the identity.
Eigen::VectorXd sampled_generator(const QuasiInterpolator& k);

}  // namespace qi_design
