// The thesis's objective (3.17): F(d) = integral_0^d E(w) / w^2 dw, for the input spectrum
// |f^|^2 ~ 1/w^2 (3.16), by composite Gauss-Legendre quadrature of the stable E(w)/w^2
// (error_kernel.h). E is analytic on [0, 1/2] for a stable prefilter, so the rule converges
// geometrically; the default (8 panels x 16 nodes) agrees with a 64-panel rule to ~1e-15.
#pragma once

#include <vector>

#include "qi_design/error_kernel.h"

namespace qi_design {

// Nodes and weights of the n-point Gauss-Legendre rule on [0, 1] (long double, Newton on P_n).
void gauss_legendre_unit(int n, std::vector<long double>* nodes, std::vector<long double>* weights);

long double objective_F(const ErrorKernel& ek, double d, int panels = 8, int nodes = 16);
double objective_F(const QuasiInterpolator& k, double d);

}  // namespace qi_design
