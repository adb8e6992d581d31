// Stage 3 of the "-stable" kernels: the largest stable prefilter of a generator
// (fit_stable_prefilter) against the one answer known in closed form, and the generator search
// (optimize_stable_measured) on a cheap objective, the compounding model, in place of the
// measured rotations qi-design uses.
#include <doctest/doctest.h>

#include <cmath>

#include "qi_design/admissibility.h"
#include "qi_design/baseline_kernels.h"
#include "qi_design/compounding_error.h"
#include "qi_design/error_kernel.h"
#include "qi_design/optimize_stable_measured.h"
#include "qi_design/shift_gain.h"
#include "qi_design/shift_response.h"
#include "qi_design/stable_prefilter.h"

using namespace qi_design;

namespace {

// q^(w) / q*(w) with q* = cap / max_u |P(u, w)| (u on a 1/512 grid: finer than the fit's).
double ratio_to_largest(const QuasiInterpolator& k, double cap, double w) {
  QuasiInterpolator g = k;
  g.ifir.resize(0);
  g.fir = Eigen::VectorXd::Ones(1);
  const ShiftResponse p(g), q(k);
  double m = 0;
  for (int i = 0; i <= 512; ++i) m = std::max(m, p.p_abs(i / 512.0, w));
  return q.q_abs(w) * m / cap;
}

}  // namespace

TEST_CASE("largest stable prefilter of the cubic B-spline: its cardinal interpolation IFIR [1/6, 2/3, 1/6]") {
  // B-spline interpolation never amplifies (|H| = 1 at tau = 0, below elsewhere), and any larger
  // prefilter would amplify at tau = 0: it is the largest stable prefilter of its generator, up to
  // the cap's 5e-4 (which the unit sum allows only near Nyquist: e_1 <= 0.16671).
  const QuasiInterpolator b = bspline_kernel(3);
  const StablePrefilterFit f = fit_stable_prefilter(b, 1, 0, 1.0005);
  REQUIRE(f.ok);
  REQUIRE(f.kernel.ifir.size() == 3);
  CHECK(f.kernel.ifir[0] == doctest::Approx(1.0 / 6).epsilon(5e-4));  // e_{-1}, e_0, e_1
  CHECK(f.kernel.ifir[1] == doctest::Approx(2.0 / 3).epsilon(5e-4));
  CHECK(f.kernel.ifir[0] <= 0.16671);
  CHECK(f.kernel.fir.size() == 1);
  // The generator is kept.
  CHECK((f.kernel.pieces - b.pieces).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("largest stable prefilter: the IFIR-FIR fit follows q* in the band and never exceeds the bound") {
  for (const QuasiInterpolator& b : {bspline_kernel(3), omoms_kernel(3)}) {
    CAPTURE(b.name);
    const StablePrefilterFit f = fit_stable_prefilter(b, 2, 2, 1.0005);
    REQUIRE(f.ok);
    CHECK(f.kernel.ifir.size() == 5);
    CHECK(f.kernel.fir.size() == 5);
    double worst = 1, over = 0;
    for (double w = 0; w <= 0.45; w += 1.0 / 64) worst = std::min(worst, ratio_to_largest(f.kernel, 1.0005, w));
    for (double w = 0; w <= 0.5; w += 1.0 / 1024) over = std::max(over, ratio_to_largest(f.kernel, 1.0005, w));
    CHECK(worst > 0.995);        // within 0.5 % of the largest stable prefilter in the band
    CHECK(over <= 1 + 1e-4);     // and not above it, on grids 4x finer than the fit's in w and u
  }
}

TEST_CASE("stage 3 search: improves its objective from the B-spline and returns a stable admissible kernel") {
  QuasiInterpolator start = bspline_kernel(3);
  start.name = "test-cubic-stable";
  start.d = 0.35;
  MeasuredSearchOptions o;
  o.evaluations = 60;
  int calls = 0;
  const MeasuredSearchResult r = optimize_stable_measured(
      {start}, [&](const QuasiInterpolator& k) { return ++calls, compounding_error_db(ErrorKernel(k)) * -1; }, o);
  CHECK(calls == r.evaluations);  // every feasible point is scored once
  CHECK(r.kernel.name == "test-cubic-stable");
  CHECK(r.kernel.d == 0.35);
  CHECK(r.start_objective - r.objective > 0.3);  // 0.3 dB of the model in 60 evaluations at least
  CHECK(shift_gain(r.kernel).gain <= 1.0005 + 1e-4);
  CHECK(check_admissibility(r.kernel).admissible);
  CHECK(-compounding_error_db(ErrorKernel(r.kernel)) == doctest::Approx(r.objective));
}

TEST_CASE("largest stable prefilter: max_gain bounds |q^| at every frequency") {
  // O-MOMS3's generator allows a larger prefilter near Nyquist than 3 (its own interpolation
  // prefilter reaches 1 / 0.238 = 4.2; q* is larger); the bound must hold on a fine grid.
  const StablePrefilterFit free = fit_stable_prefilter(omoms_kernel(3), 2, 2, 1.0005);
  const StablePrefilterFit capped = fit_stable_prefilter(omoms_kernel(3), 2, 2, 1.0005, 0.45, 1e-4, 3.0);
  REQUIRE(free.ok);
  REQUIRE(capped.ok);
  const ShiftResponse f(free.kernel), c(capped.kernel);
  double peak_free = 0, peak_capped = 0;
  for (int j = 0; j <= 1024; ++j) {
    peak_free = std::max(peak_free, f.q_abs(j / 2048.0));
    peak_capped = std::max(peak_capped, c.q_abs(j / 2048.0));
  }
  CHECK(peak_free > 3.0);
  CHECK(peak_capped <= 3.0 * (1 + 1e-3));  // the bound holds on the fit's 1/256 grid; between its points q^ may exceed it slightly
  CHECK(shift_gain(capped.kernel).gain <= 1.0005 + 1e-4);
}
