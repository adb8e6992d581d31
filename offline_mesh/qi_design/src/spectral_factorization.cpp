#include "qi_design/spectral_factorization.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

namespace qi_design {

SpectralFactor spectral_factorization(const Eigen::VectorXd& taps) {
  SpectralFactor f;
  if (taps.size() <= 1) return f;
  const int m = static_cast<int>(taps.size() / 2);
  const int deg = 2 * m;
  // p(z) = z^m e(z) = sum_{i=0..2m} taps[i] z^i (taps[i] = e_{i-m}); companion matrix.
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(deg, deg);
  for (int i = 1; i < deg; ++i) C(i, i - 1) = 1;
  for (int i = 0; i < deg; ++i) C(i, deg - 1) = -taps[i] / taps[deg];
  Eigen::EigenSolver<Eigen::MatrixXd> es(C, false);
  if (es.info() != Eigen::Success) throw std::domain_error("spectral factorization: eigen solver failed");
  using cld = std::complex<long double>;
  std::vector<cld> inner;
  for (int i = 0; i < deg; ++i) {
    cld r(es.eigenvalues()[i].real(), es.eigenvalues()[i].imag());
    for (int it = 0; it < 8; ++it) {  // Newton polish on p
      cld p = 0, dp = 0;
      for (int k = deg; k >= 0; --k) dp = dp * r + p, p = p * r + static_cast<long double>(taps[k]);
      if (std::abs(dp) == 0) break;
      r -= p / dp;
    }
    if (std::abs(std::abs(r) - 1) < 1e-9)
      throw std::domain_error("spectral factorization: the prefilter has a zero on the unit circle");
    if (std::abs(r) < 1) inner.push_back(r);
  }
  if (static_cast<int>(inner.size()) != m)
    throw std::domain_error("spectral factorization: roots are not in reciprocal pairs");
  // A(z) = prod (1 - r z^-1): coefficients in z^-1.
  std::vector<cld> a(1, 1);
  for (const cld& r : inner) {
    std::vector<cld> b(a.size() + 1, 0);
    for (size_t i = 0; i < a.size(); ++i) b[i] += a[i], b[i + 1] -= r * a[i];
    a = b;
  }
  f.causal.resize(m);
  long double a1 = 0;
  for (int i = 0; i <= m; ++i) a1 += a[i].real();
  for (int i = 1; i <= m; ++i) f.causal[i - 1] = static_cast<double>(a[i].real());
  long double e1 = 0;
  for (int i = 0; i <= deg; ++i) e1 += taps[i];
  f.gain = static_cast<double>(e1 / (a1 * a1));
  for (const cld& r : inner) f.max_root_modulus = std::max<double>(f.max_root_modulus, std::abs(r));
  return f;
}

Eigen::VectorXd spectral_product(const SpectralFactor& f) {
  const int m = static_cast<int>(f.causal.size());
  Eigen::VectorXd a(m + 1);
  a[0] = 1;
  for (int i = 0; i < m; ++i) a[i + 1] = f.causal[i];
  Eigen::VectorXd e = Eigen::VectorXd::Zero(2 * m + 1);
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= m; ++j) e[m + i - j] += f.gain * a[i] * a[j];  // z^-i from A(z), z^j from A(1/z)
  return e;
}

}  // namespace qi_design
