// A quasi-interpolator: a piecewise-polynomial generator phi and a digital prefilter
// q = FIR * IFIR^-1 (thesis ch. III). The conventions are rt_resample's KernelDef ones
// (rt_resample/include/rt_resample/kernel_def.h), so what qi-design computes is what the runtime
// applies:
// - phi has degree N and support [-W/2, W/2) made of W unit pieces; in z = x + W/2, piece j is the
//   polynomial on z in [j, j+1) in the local variable u = z - j, increasing powers:
//   pieces[j * (N + 1) + i] is the coefficient of u^i.
// - ifir holds e_{-m}..e_{m} (symmetric, sum 1), empty when there is no IFIR part; fir holds
//   d_{-r}..d_{r} (symmetric, sum 1), {1} when there is no FIR part. q^(w) = d^(w) / e^(w).
// Frequencies w are in cycles per sample: phi^(w) = integral phi(x) exp(-2 pi i w x) dx.
#pragma once

#include <Eigen/Core>
#include <string>

namespace qi_design {

struct QuasiInterpolator {
  std::string name;
  int degree = 0;          // N
  int support = 1;         // W
  Eigen::VectorXd pieces;  // W * (N + 1) coefficients, see above
  Eigen::VectorXd ifir;    // e_{-m}..e_{m}, or empty
  Eigen::VectorXd fir = Eigen::VectorXd::Ones(1);  // d_{-r}..d_{r}
  double d = 0;            // optimization bandwidth of F(d); 0 for kernels not optimized
};

// phi(x) (0 outside [-W/2, W/2)).
double evaluate_generator(const QuasiInterpolator& k, double x);

// Coefficients of piece j (N + 1 numbers, increasing powers of u).
Eigen::VectorXd generator_piece(const QuasiInterpolator& k, int j);

// Throws std::invalid_argument with a message naming the problem when the sizes are inconsistent
// or the taps are not symmetric.
void validate_quasi_interpolator(const QuasiInterpolator& k);

}  // namespace qi_design
