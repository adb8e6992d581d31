// Approximation order in the spatial domain, independently of the spectral series that assigns
// the order: a scheme of order L reproduces polynomials of degree < L exactly (Strang-Fix /
// quasi-interpolation), and misses degree L. Samples of f on [-200, 200] are prefiltered by
// solving the banded IFIR system (boundary effects decay geometrically) and the FIR, and the
// reconstruction sum_k c_k phi(x - k) is evaluated near the centre at off-grid points.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "qi_design/baseline_kernels.h"
#include "qi_design/quasi_interpolator.h"
#include "test_kernels.h"

using namespace qi_design;

namespace {

// Max reconstruction error of f(x) = (x / 3)^p near the centre.
double reproduction_error(const QuasiInterpolator& k, int p) {
  // samples at k = -200..200: the prefilter's taps decay below 1e-16 by then (the quintic's IFIR,
  // with a gain of ~150 at Nyquist, needed more than the 60 that sufficed up to the cubic)
  const int n = 401, c = 200;
  Eigen::VectorXd f(n);
  for (int i = 0; i < n; ++i) f[i] = std::pow((i - c) / 3.0, p);
  Eigen::VectorXd coef = f;
  if (k.ifir.size() > 0) {
    const int m = static_cast<int>(k.ifir.size() / 2);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = -m; j <= m; ++j)
        if (i + j >= 0 && i + j < n) A(i, i + j) = k.ifir[m + j];
    coef = A.partialPivLu().solve(f);
  }
  if (k.fir.size() > 1) {
    const int r = static_cast<int>(k.fir.size() / 2);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    for (int i = r; i < n - r; ++i)
      for (int j = -r; j <= r; ++j) g[i] += k.fir[r + j] * coef[i + j];
    coef = g;
  }
  double worst = 0;
  for (double x : {-3.3, -0.5, 0.0, 0.37, 1.0, 2.71}) {
    double v = 0;
    for (int i = c - 20; i <= c + 20; ++i) v += coef[i] * evaluate_generator(k, x - (i - c));
    worst = std::max(worst, std::fabs(v - std::pow(x / 3.0, p)));
  }
  return worst;
}

}  // namespace

TEST_CASE("every committed kernel reproduces polynomials below its order, and no more") {
  for (const auto& d : rt_resample::generated::kKernels) {
    const QuasiInterpolator k = qi_test::from_kernel_def(d);
    const std::string name = d.name;
    CAPTURE(name);
    for (int p = 0; p < d.order; ++p) {
      CAPTURE(p);
      CHECK(reproduction_error(k, p) < 1e-10);
    }
    CHECK(reproduction_error(k, d.order) > 1e-7);  // the order is tight (O-MOMS5: 2e-6)
  }
}
