// Steady-state factorization of a symmetric IFIR filter (thesis section 3.6: the rows of the
// banded LU factors of the IFIR matrix converge to constants): for taps e_{-m}..e_{m} with
// e^(w) > 0 everywhere,
//   e(z) = sum_k e_k z^k = gain * A(z) A(1/z),  A(z) = 1 + sum_{i=1..m} a_i z^-i,
// with A minimum phase (all its roots strictly inside the unit circle). The roots of z^m e(z)
// come in pairs (r, 1/r); A takes the inner ones, polished by Newton steps in long double, and
// gain = e(1) / A(1)^2. Throws std::domain_error when e has a root on the unit circle.
#pragma once

#include <Eigen/Core>

namespace qi_design {

struct SpectralFactor {
  Eigen::VectorXd causal;  // a_1..a_m
  double gain = 1;
  double max_root_modulus = 0;  // largest |root| of A (< 1)
};

SpectralFactor spectral_factorization(const Eigen::VectorXd& taps);

// gain * A(z) A(1/z) as taps e_{-m}..e_{m} (to check a factorization).
Eigen::VectorXd spectral_product(const SpectralFactor& f);

}  // namespace qi_design
