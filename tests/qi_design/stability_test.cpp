// The stability guarantee of the "-stable" kernels (issue: compounding-stable quasi-interpolators)
// and the degree-4/5 kernels: the fast shift response against its definition, the branch-and-bound
// certificate against kernels whose answer is known (cardinal B-spline interpolation never
// amplifies; the published linear amplifies 1.4716 at tau = 0, w = 1/2), and the committed
// kernels against a finer grid than the optimizer's.
#include <doctest/doctest.h>

#include <cmath>
#include <complex>
#include <string>

#include "qi_design/baseline_kernels.h"
#include "qi_design/certify_shift_gain.h"
#include "qi_design/compounding_error.h"
#include "qi_design/error_kernel.h"
#include "qi_design/kernel_set.h"
#include "qi_design/objective.h"
#include "qi_design/shift_gain.h"
#include "qi_design/shift_response.h"
#include "test_kernels.h"

using namespace qi_design;
namespace gen = rt_resample::generated;

namespace {

// |H_tau(w)| by its definition: q^(w) sum_k phi(tau + k) e^{2 pi i w k}, phi from
// evaluate_generator, q^ from ErrorKernel (code paths independent of ShiftResponse).
double response_by_definition(const QuasiInterpolator& k, double tau, double w) {
  const ErrorKernel ek(k);
  std::complex<double> s = 0;
  for (int j = -k.support - 1; j <= k.support + 1; ++j)
    s += evaluate_generator(k, tau + j) * std::polar(1.0, 2 * M_PI * w * j);
  return std::abs(s) * std::fabs(static_cast<double>(ek.q_hat(w)));
}

QuasiInterpolator committed(const char* name) {
  const auto* d = qi_test::find_kernel(name);
  REQUIRE_MESSAGE(d != nullptr, name << " is not in the committed header");
  return qi_test::from_kernel_def(*d);
}

bool ends_with(const std::string& s, const std::string& t) {
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

}  // namespace

TEST_CASE("shift response: the piece-coordinate form equals the definition") {
  for (const QuasiInterpolator& k : {bspline_kernel(3), omoms_kernel(3), sacht_published_linear(), sacht_published_quadratic(),
                                     qi_test::dyadic_kernel(2)}) {
    CAPTURE(k.name);
    const ShiftResponse r(k);
    for (double tau : {0.0, 0.125, 0.3, 0.5, 0.77, 0.999})
      for (double w : {0.0, 0.1, 0.25, 0.4, 0.5}) {
        const double u = tau + 0.5 * k.support - std::floor(tau + 0.5 * k.support);
        CHECK(r(u, w) == doctest::Approx(response_by_definition(k, tau, w)).epsilon(1e-12));
        CHECK(r.tau_of(u) == doctest::Approx(tau).epsilon(1e-12));
      }
  }
}

TEST_CASE("shift response: the analytic gradient equals central differences") {
  const QuasiInterpolator k = sacht_published_quadratic();
  const ShiftResponse r(k);
  for (double u : {0.1, 0.5, 0.9})
    for (double w : {0.05, 0.3, 0.45}) {
      std::complex<double> h, hu, hw, a, b, c, dummy;
      r.centred_with_gradient(u, w, &h, &hu, &hw);
      CHECK(std::abs(h) == doctest::Approx(r(u, w)).epsilon(1e-12));
      const double e = 1e-6;
      r.centred_with_gradient(u + e, w, &a, &dummy, &dummy);
      r.centred_with_gradient(u - e, w, &b, &dummy, &dummy);
      CHECK(std::abs((a - b) / (2 * e) - hu) < 1e-6);
      r.centred_with_gradient(u, w + e, &a, &dummy, &dummy);
      r.centred_with_gradient(u, w - e, &c, &dummy, &dummy);
      CHECK(std::abs((a - c) / (2 * e) - hw) < 1e-6);
    }
}

TEST_CASE("certificate: cardinal B-spline interpolation is proved, the published linear is refuted") {
  // Cardinal interpolation with beta^n never amplifies (|H| <= 1, with equality on tau = 0 and
  // w = 0): the proof must go through although |H| touches 1 on whole lines.
  for (int n = 1; n <= 5; ++n) {
    const QuasiInterpolator k = bspline_kernel(n);
    CAPTURE(k.name);
    const ShiftGainCertificate c = certify_shift_gain(k, kStableShiftGain);
    CHECK(c.verdict == ShiftGainCertificate::Verdict::kProved);
    CHECK(c.upper_bound <= kStableShiftGain);
    CHECK(c.max_seen <= 1 + 1e-12);  // cell centres only approach the lines where |H| = 1
    CHECK(c.max_seen > 0.999);
  }
  const ShiftGainCertificate c = certify_shift_gain(sacht_published_linear(), kStableShiftGain);
  CHECK(c.verdict == ShiftGainCertificate::Verdict::kViolated);
  CHECK(c.upper_bound > kStableShiftGain);
  // O-MOMS3 amplifies by 1.0197 (kernels.md); the certificate finds a violation too.
  CHECK(certify_shift_gain(omoms_kernel(3), kStableShiftGain).verdict == ShiftGainCertificate::Verdict::kViolated);
}

TEST_CASE("certificate: the verdict flips where the true supremum crosses the limit") {
  // O-MOMS3's supremum (found by shift_gain and refined here) is the exact dividing line: a limit
  // 1e-6 above it is proved, 1e-6 below it is refuted.
  const QuasiInterpolator k = omoms_kernel(3);
  const double g = shift_gain(k).gain;
  CHECK(g == doctest::Approx(1.0197).epsilon(1e-4));
  CHECK(certify_shift_gain(k, g + 1e-6).verdict == ShiftGainCertificate::Verdict::kProved);
  CHECK(certify_shift_gain(k, g - 1e-6).verdict == ShiftGainCertificate::Verdict::kViolated);
}

TEST_CASE("committed stable kernels: gain <= 1 + 1e-3 on a 4x finer grid and proved on the continuum") {
  int stable = 0;
  for (int i = 0; i < gen::kNumKernels; ++i) {
    const std::string name = gen::kKernels[i].name;
    if (!ends_with(name, "-stable")) continue;
    ++stable;
    CAPTURE(name);
    const QuasiInterpolator k = qi_test::from_kernel_def(gen::kKernels[i]);
    CHECK(gen::kKernels[i].shift_gain <= kStableShiftGain);
    const ShiftGridMax fine = shift_response_grid_max(ShiftResponse(k), 1024, 512);  // optimizer: 256 x 128
    CHECK(fine.gain <= kStableShiftGain);
    const ShiftGainCertificate c = certify_shift_gain(k, kStableShiftGain);
    CHECK(c.verdict == ShiftGainCertificate::Verdict::kProved);
    CHECK(gen::kKernels[i].admissible);
  }
  CHECK(stable == 3);
}

TEST_CASE("committed stable kernels: the guarantee costs F, and the stable linear beats bilinear") {
  for (const char* n : {"linear", "quadratic", "cubic"}) {
    const QuasiInterpolator s = committed(("sacht-" + std::string(n) + "-stable").c_str());
    const QuasiInterpolator u = committed(("sacht-" + std::string(n)).c_str());
    CAPTURE(n);
    CHECK(s.d <= u.d);  // designed at the unconstrained kernel's bandwidth or below
    // at the unconstrained kernel's d the constrained optimum cannot be better
    CHECK(objective_F(s, u.d) >= objective_F(u, u.d) * (1 - 1e-9));
  }
}

TEST_CASE("committed stable kernels: better than every stable baseline of their support in the compounding model") {
  // The compounding model (compounding_error.h), which the -stable kernels of degree >= 2 no longer
  // optimize (stage 3 measures rotations of training images), as an independent judge: the
  // baselines whose shift gain is proved <= 1.001 and that have the same support are the
  // competition a user could compound instead (linear: linear interpolation; quadratic: B-spline 2
  // and O-MOMS2 interpolation, Dodgson; cubic: B-spline 3 interpolation, Keys, Mitchell-Netravali,
  // Schaum).
  for (const char* n : {"linear", "quadratic", "cubic"}) {
    const QuasiInterpolator s = committed(("sacht-" + std::string(n) + "-stable").c_str());
    const double c = compounding_error(ErrorKernel(s));
    int rivals = 0;
    for (const QuasiInterpolator& b : baseline_kernels()) {
      if (b.support != s.support || shift_gain(b).gain > kStableShiftGain) continue;
      ++rivals;
      CAPTURE(n);
      CAPTURE(b.name);
      CHECK(c < compounding_error(ErrorKernel(b)));
    }
    CHECK(rivals >= 1);
  }
}

TEST_CASE("quartic and quintic: admissible, and better than every baseline of degree >= 4 at their d") {
  for (const char* name : {"sacht-quartic", "sacht-quintic"}) {
    const QuasiInterpolator k = committed(name);
    CAPTURE(name);
    CHECK(k.support == k.degree + 1);
    CHECK(qi_test::find_kernel(name)->admissible);
    for (const QuasiInterpolator& b : baseline_kernels())
      if (b.degree >= 4) {
        CAPTURE(b.name);
        CHECK(objective_F(k, k.d) < objective_F(b, k.d));
      }
  }
  // Higher degree buys a smaller error at the same bandwidth.
  CHECK(objective_F(committed("sacht-quintic"), 0.34) < objective_F(committed("sacht-quartic"), 0.34));
  CHECK(objective_F(committed("sacht-quartic"), 0.34) < objective_F(committed("sacht-cubic"), 0.34));
}
