// The error kernel E(w) (thesis (3.31)) and the objective F(d) against independent evaluations:
// - a quad-precision (113-bit) evaluation of the *naive* closed form 1 - 2 q phi + q^2 a, with phi^
//   and the autocorrelation by Gauss-Legendre quadrature (no series, no jump formula), on kernels
//   whose coefficients are exact binary fractions (so E(0) = 0 holds exactly in any precision);
// - the infinite-sum definition (3.3) summed far out;
// - numbers published in the thesis and in the issue.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "qi_design/baseline_kernels.h"
#include "qi_design/error_kernel.h"
#include "qi_design/generator_space.h"
#include "qi_design/kernel_record.h"
#include "qi_design/objective.h"
#include "test_kernels.h"

#if defined(QI_TEST_FLOAT128)
#if __has_include(<quadmath.h>)
#include <quadmath.h>
#else
// clang (the fuzz preset) has __float128 but not GCC's quadmath.h: libquadmath's cosine itself.
extern "C" __float128 cosq(__float128);
#endif
using quad = __float128;
static quad qcos(quad x) { return cosq(x); }
static quad qabs(quad x) { return x < 0 ? -x : x; }
#else
using quad = long double;  // aarch64: long double is IEEE binary128
static quad qcos(quad x) { return std::cos(x); }
static quad qabs(quad x) { return std::fabs(x); }
#endif

using namespace qi_design;

namespace {

quad qpi() {
  // pi to 113 bits by Machin's formula in quad.
  auto atan_inv = [](int n) {
    quad x = static_cast<quad>(1) / n, x2 = x * x, term = x, sum = 0;
    for (int k = 0; k < 200; ++k) {
      sum += (k % 2 ? -term : term) / (2 * k + 1);
      term *= x2;
    }
    return sum;
  };
  return 4 * (4 * atan_inv(5) - atan_inv(239));
}

// Gauss-Legendre on [0, 1] in quad precision.
void quad_gauss(int n, std::vector<quad>* x, std::vector<quad>* w) {
  const quad pi = qpi();
  x->assign(n, 0);
  w->assign(n, 0);
  for (int i = 0; i < n; ++i) {
    quad t = qcos(pi * (i + static_cast<quad>(0.75)) / (n + static_cast<quad>(0.5))), dp = 0;
    for (int it = 0; it < 100; ++it) {
      quad p0 = 1, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const quad p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1);
      const quad dt = p1 / dp;
      t -= dt;
      if (qabs(dt) < static_cast<quad>(1e-33L)) break;
    }
    (*x)[i] = (1 - t) / 2;
    (*w)[i] = 1 / ((1 - t * t) * dp * dp);
  }
}

struct QuadReference {
  const QuasiInterpolator& k;
  std::vector<quad> gx, gw;
  explicit QuadReference(const QuasiInterpolator& kk) : k(kk) { quad_gauss(40, &gx, &gw); }
  quad piece(int j, quad u) const {
    quad v = 0;
    for (int i = k.degree; i >= 0; --i) v = v * u + static_cast<quad>(k.pieces[j * (k.degree + 1) + i]);
    return v;
  }
  quad phi_hat(quad w) const {
    const quad th = 2 * qpi() * w;
    quad s = 0;
    for (int j = 0; j < k.support; ++j)
      for (size_t q = 0; q < gx.size(); ++q)
        s += gw[q] * piece(j, gx[q]) * qcos(th * (gx[q] + j - static_cast<quad>(k.support) / 2));
    return s;
  }
  quad autocorr(int s) const {
    quad a = 0;
    for (int j = s; j < k.support; ++j)
      for (size_t q = 0; q < gx.size(); ++q) a += gw[q] * piece(j, gx[q]) * piece(j - s, gx[q]);
    return a;
  }
  quad cos_sum(const Eigen::VectorXd& t, quad w) const {
    if (t.size() == 0) return 1;
    const int m = static_cast<int>(t.size() / 2);
    quad v = t[m];
    for (int i = 1; i <= m; ++i) v += 2 * static_cast<quad>(t[m + i]) * qcos(2 * qpi() * i * w);
    return v;
  }
  quad E_over_w2(quad w) const {
    quad a = autocorr(0);
    for (int s = 1; s < k.support; ++s) a += 2 * autocorr(s) * qcos(2 * qpi() * s * w);
    const quad q = cos_sum(k.fir, w) / cos_sum(k.ifir, w), ph = phi_hat(w);
    return (1 - 2 * q * ph + q * q * a) / (w * w);  // the naive form, rescued only by 113 bits
  }
};

const std::vector<double> kProbe = {1e-7, 1e-5, 1e-3, 0.01, 0.03, 0.0624999, 0.0625001, 0.1, 0.25, 0.4, 0.5};

}  // namespace

TEST_CASE("dyadic test kernels satisfy the constraints exactly") {
  for (int n = 1; n <= 3; ++n) {
    const QuasiInterpolator k = qi_test::dyadic_kernel(n);
    CHECK(generator_constraint_residual(n, n + 1, k.pieces) == 0.0);
    CHECK(k.ifir.sum() == 1.0);
  }
}

TEST_CASE("E(w)/w^2 matches a 113-bit naive evaluation from w = 1e-7 to 1/2") {
  for (int n = 1; n <= 3; ++n) {
    const QuasiInterpolator k = qi_test::dyadic_kernel(n);
    const ErrorKernel ek(k);
    const QuadReference ref(k);
    for (double w : kProbe) {
      const double ours = static_cast<double>(ek.E_over_w2(w));
      const double exact = static_cast<double>(ref.E_over_w2(w));
      CAPTURE(n);
      CAPTURE(w);
      CHECK(ours == doctest::Approx(exact).epsilon(1e-13));
      // phi^ from the jump formula / moment series against quadrature
      CHECK(static_cast<double>(ek.phi_hat(w)) == doctest::Approx(static_cast<double>(ref.phi_hat(w))).epsilon(1e-15));
    }
  }
}

TEST_CASE("the naive double-precision form really is unusable near 0 (what the series fixes)") {
  const QuasiInterpolator k = qi_test::dyadic_kernel(2);
  const ErrorKernel ek(k);
  const QuadReference ref(k);
  const double w = 1e-5;
  const double ph = static_cast<double>(ek.phi_hat(w)), q = static_cast<double>(ek.q_hat(w)),
               a = static_cast<double>(ek.a_hat(w));
  const double naive = (1 - 2 * q * ph + q * q * a) / (w * w);
  const double exact = static_cast<double>(ref.E_over_w2(w));
  CHECK(std::fabs(naive - exact) > 1e-3 * std::fabs(exact));
}

TEST_CASE("closed form (3.31) equals the infinite-sum error kernel (3.3)") {
  for (const QuasiInterpolator& k : {omoms_kernel(3), bspline_kernel(5), sacht_published_quadratic()}) {
    const ErrorKernel ek(k);
    for (double w : {0.05, 0.2, 0.37, 0.5}) {
      const long double q = ek.q_hat(w), ph = ek.phi_hat(w);
      // partial sums to M and 2M; the tail of a discontinuous phi decays like 1/M, so Richardson
      // extrapolation 2 S(2M) - S(M) removes it
      long double s1 = 0, s2 = 0;
      for (int n = 1; n <= 40000; ++n) {
        const long double a = ek.phi_hat(w + n), b = ek.phi_hat(w - n);
        s2 += a * a + b * b;
        if (n == 20000) s1 = s2;
      }
      const long double alias = 2 * s2 - s1;
      const long double E33 = (1 - q * ph) * (1 - q * ph) + q * q * alias;
      CAPTURE(k.name);
      CAPTURE(w);
      CHECK(static_cast<double>(ek.E(w)) == doctest::Approx(static_cast<double>(E33)).epsilon(1e-9));
    }
  }
}

TEST_CASE("F(d): quadrature converged, fast basis path equal to the reference path") {
  for (const QuasiInterpolator& k : {qi_test::dyadic_kernel(3), sacht_published_quadratic(), omoms_kernel(5)}) {
    const ErrorKernel ek(k);
    for (double d : {0.1, 0.34, 0.5}) {
      const long double f = objective_F(ek, d);
      const long double fine = objective_F(ek, d, 64, 24);
      const long double fast = objective_F(ek, make_quadrature_basis(k.degree, k.support, d));
      CAPTURE(k.name);
      CAPTURE(d);
      CHECK(static_cast<double>(f) == doctest::Approx(static_cast<double>(fine)).epsilon(1e-12));
      CHECK(static_cast<double>(fast) == doctest::Approx(static_cast<double>(f)).epsilon(1e-13));
    }
  }
}

TEST_CASE("published numbers: F(0.34) of the published quadratic, shift gains, Dodgson vs Mitchell") {
  // Issue 3: the published quadratic evaluates to F(0.34) ~ 1.032e-3.
  CHECK(objective_F(sacht_published_quadratic(), 0.34) == doctest::Approx(1.032e-3).epsilon(5e-4));
  // NOTES.md (section 3.5.1): worst-case gain ~1.47 (linear, tau = 0, w = 1/2), ~1.13 (quadratic, tau = 1/2).
  const KernelRecord lin = derive_kernel_record(sacht_published_linear(), "published");
  const KernelRecord qua = derive_kernel_record(sacht_published_quadratic(), "published");
  CHECK(lin.shift.gain == doctest::Approx(1.47).epsilon(0.005));
  CHECK(lin.shift.w == doctest::Approx(0.5));
  CHECK(std::fmod(lin.shift.tau + 1e-9, 1.0) < 1e-6);
  CHECK(qua.shift.gain == doctest::Approx(1.13).epsilon(0.005));
  // (for odd W the integer positions sit half-way between the knots: the "half-pixel alignment")
  CHECK(qua.shift.tau == doctest::Approx(0.0));
  // Thesis section 3.3: both have order 2; Dodgson's constant is larger by about 0.0004.
  const KernelRecord dod = derive_kernel_record(dodgson_kernel(), "baseline");
  const KernelRecord mit = derive_kernel_record(mitchell_kernel(1.0 / 3, 1.0 / 3), "baseline");
  CHECK(dod.order == 2);
  CHECK(mit.order == 2);
  CHECK(dod.asymptotic_constant - mit.asymptotic_constant == doctest::Approx(0.0004).epsilon(0.15));
}

TEST_CASE("approximation order from the Taylor series of E matches the theory") {
  struct Case {
    QuasiInterpolator k;
    int order;
  };
  const std::vector<Case> cases = {
      {nearest_kernel(), 1},  {bspline_kernel(1), 2},   {bspline_kernel(2), 3},  {bspline_kernel(3), 4},
      {bspline_kernel(4), 5}, {bspline_kernel(5), 6},   {omoms_kernel(2), 3},    {omoms_kernel(3), 4},
      {omoms_kernel(5), 6},   {keys_kernel(-0.5), 3},   {keys_kernel(-0.75), 1}, {mitchell_kernel(1.0 / 3, 1.0 / 3), 2},
      {dodgson_kernel(), 2},  {schaum3_kernel(), 4},    {sacht_published_linear(), 1}, {sacht_published_quadratic(), 1}};
  for (const Case& c : cases) {
    CAPTURE(c.k.name);
    CHECK(approximation_order(ErrorKernel(c.k).E_series()) == c.order);
  }
}

TEST_CASE("baseline generators equal their published piecewise definitions") {
  // Thevenaz, Blu & Unser (2000) reference implementation values.
  CHECK(evaluate_generator(omoms_kernel(2), 0) == doctest::Approx(43.0 / 60));
  CHECK(evaluate_generator(omoms_kernel(2), 1) == doctest::Approx(17.0 / 120));
  CHECK(evaluate_generator(omoms_kernel(3), 0) == doctest::Approx(13.0 / 21));
  CHECK(evaluate_generator(omoms_kernel(3), 1.25) == doctest::Approx(0.75 * 0.75 * 0.75 / 6 + 0.75 / 42));
  CHECK(evaluate_generator(omoms_kernel(5), 0) == doctest::Approx(229.0 / 440));
  CHECK(evaluate_generator(bspline_kernel(5), 0) == doctest::Approx(11.0 / 20));
  CHECK(evaluate_generator(bspline_kernel(4), 0) == doctest::Approx(115.0 / 192));
  CHECK(evaluate_generator(bspline_kernel(3), 1) == doctest::Approx(1.0 / 6));
  CHECK(evaluate_generator(dodgson_kernel(), 1) == doctest::Approx(0.0));
  CHECK(evaluate_generator(dodgson_kernel(), 0.75) == doctest::Approx(0.25 - 0.0625));
  CHECK(evaluate_generator(schaum3_kernel(), 1.5) == doctest::Approx(1.5 * (1.5 * (1 - 1.5 / 6) - 11.0 / 6) + 1));
  CHECK(evaluate_generator(keys_kernel(-0.5), 0.5) == doctest::Approx(1.5 * 0.125 - 2.5 * 0.25 + 1));
  // even symmetry of every baseline
  for (const QuasiInterpolator& k : {omoms_kernel(2), omoms_kernel(5), keys_kernel(-0.5), mitchell_kernel(1.0 / 3, 1.0 / 3),
                                     dodgson_kernel(), schaum3_kernel(), bspline_kernel(4)})
    for (double x : {0.1, 0.3, 0.77, 1.2, 1.9, 2.4})
      CHECK(evaluate_generator(k, x) == doctest::Approx(evaluate_generator(k, -x)).epsilon(1e-13));
}
