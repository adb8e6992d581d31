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

// The same rule with everything that does not depend on the coefficients precomputed for one
// shape (N, W) and bandwidth d: the Fourier transforms of the piece monomials at the nodes (by
// 40-point Gauss-Legendre in long double, an evaluation independent of ErrorKernel's closed form)
// and cos(2 pi k w). Used by the optimizer, where F is evaluated ~10^6 times.
struct QuadratureBasis {
  int degree = 0, support = 0;
  double d = 0;
  std::vector<long double> nodes, weights;  // weights include the panel width
  std::vector<long double> phi_basis;       // nodes x W(N+1): phi^(w_i) = sum_c basis * pieces[c]
  std::vector<long double> cos_k;           // nodes x kMaxCos
};
QuadratureBasis make_quadrature_basis(int degree, int support, double d, int panels = 8, int nodes = 16);
long double objective_F(const ErrorKernel& ek, const QuadratureBasis& basis);
double objective_F(const QuasiInterpolator& k, double d);

}  // namespace qi_design
