// The optimizer: generator space, Nelder-Mead, deterministic starts that exclude the published
// point, and fast searches that must reach the thesis's published optima (or better) from them.
#include <doctest/doctest.h>

#include <cmath>

#include "qi_design/baseline_kernels.h"
#include "qi_design/compounding_error.h"
#include "qi_design/generator_space.h"
#include "qi_design/nelder_mead.h"
#include "qi_design/objective.h"
#include "qi_design/optimize_quasi_interpolator.h"
#include "qi_design/shift_gain.h"
#include "test_kernels.h"

using namespace qi_design;

TEST_CASE("generator space: dimensions of Blu's parametrization, published kernels inside") {
  // before symmetry: 3, 7, 13 (issue 3 / Theorem III.2); after symmetry and normalization: 1, 3, 6
  for (int n = 1; n <= 3; ++n) {
    const GeneratorSpace s = make_generator_space(n, n + 1, false, false);
    CHECK(s.dim() + 1 == (n == 1 ? 3 : n == 2 ? 7 : 13));  // + the normalization
  }
  CHECK(make_generator_space(1, 2).dim() == 1);
  CHECK(make_generator_space(2, 3).dim() == 3);
  CHECK(make_generator_space(3, 4).dim() == 6);
  CHECK(generator_constraint_residual(1, 2, sacht_published_linear().pieces) < 1e-15);
  CHECK(generator_constraint_residual(2, 3, sacht_published_quadratic().pieces) < 1e-15);
  // coordinates round-trip
  const GeneratorSpace s = make_generator_space(2, 3);
  const Eigen::VectorXd p = sacht_published_quadratic().pieces;
  CHECK((s.pieces(s.coordinates(p)) - p).cwiseAbs().maxCoeff() < 1e-14);
  // continuity is a real constraint
  CHECK(make_generator_space(2, 3, true).dim() < s.dim());
  CHECK(generator_constraint_residual(2, 3, bspline_kernel(2).pieces, true) < 1e-15);
  CHECK(generator_constraint_residual(2, 3, omoms_kernel(2).pieces, true) > 1e-3);  // O-MOMS2 is discontinuous
}

TEST_CASE("Nelder-Mead minimizes the Rosenbrock function") {
  auto rosen = [](const Eigen::VectorXd& x) {
    double f = 0;
    for (int i = 0; i + 1 < x.size(); ++i) f += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
    return f;
  };
  NelderMeadOptions o;
  o.initial_step = 0.5;
  const NelderMeadResult r = nelder_mead(rosen, Eigen::Vector3d(-1.2, 1, 0.5), o);
  CHECK(r.f < 1e-12);
  CHECK((r.x - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff() < 1e-5);
}

TEST_CASE("starts are deterministic, stable and keep away from excluded points") {
  SearchOptions o;
  o.degree = 2;
  o.starts = 40;
  o.excluded = {sacht_published_quadratic()};
  o.exclusion_radius = 0.1;
  const GeneratorSpace s = make_generator_space(2, 3);
  const auto a = search_starts(o, s), b = search_starts(o, s);
  REQUIRE(a.size() == 40);
  for (size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i] == b[i]);
    const QuasiInterpolator k = kernel_from_unknowns(o, s, a[i]);
    double dist = (k.pieces - o.excluded[0].pieces).cwiseAbs().maxCoeff();
    dist = std::max(dist, (k.ifir - o.excluded[0].ifir).cwiseAbs().maxCoeff());
    CHECK(dist >= 0.1);
    CHECK(std::isfinite(search_objective(o, s, make_quadrature_basis(2, 3, 0.34), a[i])));
  }
  o.seed += 1;
  CHECK(search_starts(o, s)[0] != a[0]);
}

TEST_CASE("fast search, quadratic at d = 0.34: reaches the published objective from excluding starts") {
  SearchOptions o;
  o.degree = 2;
  o.starts = 8;
  o.excluded = {sacht_published_quadratic()};
  o.exclusion_radius = 0.05;
  const std::vector<LocalOptimum> r = minimize_F(o, 0.34);
  const double F_pub = objective_F(sacht_published_quadratic(), 0.34);
  MESSAGE("F(0.34): search " << r.front().F << ", published " << F_pub);
  CHECK(r.front().F <= F_pub);
  CHECK(r.front().F == doctest::Approx(1.029e-3).epsilon(1e-3));  // issue 3: F ~ 1.029e-3 reachable
  CHECK_WITHIN(r.front().kernel.ifir[2], PublishedQuadratic::e0, 1e-2);
}

TEST_CASE("fast search, linear at d = 0.5: lands on the published linear within 1e-3") {
  SearchOptions o;
  o.degree = 1;
  o.starts = 4;
  o.excluded = {sacht_published_linear()};
  o.exclusion_radius = 0.05;
  const LocalOptimum best = minimize_F(o, 0.5).front();
  using P = PublishedLinear;
  CHECK_WITHIN(best.kernel.pieces[0], P::c00, 1e-3);
  CHECK_WITHIN(best.kernel.pieces[1], P::b00, 1e-3);
  CHECK_WITHIN(best.kernel.ifir[2], P::e0, 1e-3);
  CHECK_WITHIN(best.kernel.ifir[4], P::e2, 1e-3);
  CHECK(best.F <= objective_F(sacht_published_linear(), 0.5) * (1 + 1e-6));
}

TEST_CASE("fast design, quadratic: the binary search lands within 0.01 of the thesis's d = 0.34") {
  SearchOptions o;
  o.degree = 2;
  o.starts = 4;
  o.bisection_steps = 6;
  o.excluded = {sacht_published_quadratic()};
  const DesignResult r = design_quasi_interpolator(o);
  CHECK(std::fabs(r.kernel.d - 0.34) <= 0.01);
  CHECK(r.admissibility.admissible);
  CHECK(r.steps.front().d == 0.5);
  CHECK_FALSE(r.steps.front().admissible);  // F(0.5) overshoots: the reason for the binary search
}

TEST_CASE("fast search, cubic at d = 0.35: e0 and e2 near the thesis's cubic") {
  SearchOptions o;
  o.degree = 3;
  o.starts = 6;
  const LocalOptimum best = minimize_F(o, 0.35).front();
  CHECK_WITHIN(best.kernel.ifir[2], PublishedCubic::e0, 5e-3);
  CHECK_WITHIN(best.kernel.ifir[4], PublishedCubic::e2, 2e-3);
  CHECK(check_admissibility(best.kernel).admissible);
}

TEST_CASE("FIR and FIR-IFIR searches run and the IFIR beats the FIR of the same width") {
  SearchOptions fir;
  fir.degree = 2;
  fir.starts = 3;
  fir.ifir_half = 0;
  fir.fir_half = 2;
  SearchOptions ifir = fir;
  ifir.ifir_half = 2;
  ifir.fir_half = 0;
  SearchOptions both = fir;
  both.ifir_half = 1;
  both.fir_half = 1;
  const double f_fir = minimize_F(fir, 0.34).front().F;
  const double f_ifir = minimize_F(ifir, 0.34).front().F;
  const LocalOptimum f_both = minimize_F(both, 0.34).front();
  MESSAGE("F(0.34): FIR5 " << f_fir << ", IFIR5 " << f_ifir << ", FIR3-IFIR3 " << f_both.F);
  CHECK(f_ifir < f_fir);  // thesis section 3.4: FIR filters led to the worst results
  CHECK(f_both.kernel.fir.size() == 3);
  CHECK(f_both.kernel.ifir.size() == 3);
  CHECK(std::isfinite(f_both.F));
}

TEST_CASE("bad search parameters are rejected with a message") {
  SearchOptions o;
  CHECK_THROWS_AS(minimize_F(o, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(minimize_F(o, 0.7), std::invalid_argument);
  CHECK_THROWS_AS(make_generator_space(2, 2), std::invalid_argument);
}

TEST_CASE("a continuous (R = 0) search keeps phi continuous and pays for it in F") {
  SearchOptions o;
  o.degree = 2;
  o.starts = 3;
  SearchOptions c = o;
  c.continuous = true;
  const LocalOptimum free = minimize_F(o, 0.34).front();
  const LocalOptimum cont = minimize_F(c, 0.34).front();
  CHECK(generator_constraint_residual(2, 3, cont.kernel.pieces, true) < 1e-12);
  CHECK(generator_constraint_residual(2, 3, free.kernel.pieces, true) > 1e-4);  // the optimum is discontinuous
  CHECK(cont.F > free.F);
}

TEST_CASE("variable projection: the exact generator optimum for given taps beats Nelder-Mead over the generator") {
  // For fixed taps F is a convex quadratic in the generator coordinates, so project_generator's
  // answer is the minimum: Nelder-Mead started there cannot improve it, and from an arbitrary
  // point it only gets close.
  SearchOptions o;
  o.degree = 4;
  o.support = 5;
  o.starts = 2;
  const GeneratorSpace s = make_generator_space(4, 5, false);
  const QuadratureBasis b = make_quadrature_basis(4, 5, 0.36);
  for (const Eigen::VectorXd& x : search_starts(o, s)) {
    const Eigen::VectorXd p = project_generator(o, s, b, x);
    const double fp = search_objective(o, s, b, p);
    CHECK(fp < search_objective(o, s, b, x));
    auto over_theta = [&](const Eigen::VectorXd& th) {
      Eigen::VectorXd y = p;
      y.head(s.dim()) = th;
      return search_objective(o, s, b, y);
    };
    CHECK(nelder_mead(over_theta, p.head(s.dim())).f >= fp * (1 - 1e-9));
    CHECK(nelder_mead(over_theta, x.head(s.dim())).f >= fp * (1 - 1e-9));
    CHECK((p.tail(p.size() - s.dim()) - x.tail(x.size() - s.dim())).norm() == 0);  // taps untouched
  }
}

TEST_CASE("stable search, linear at d = 0.5: shift gain within the bound, F paid for it") {
  SearchOptions o;
  o.degree = 1;
  o.starts = 4;
  o.max_shift_gain = kStableShiftGain;
  const LocalOptimum best = minimize_F(o, 0.5).front();
  const double g = shift_gain(best.kernel).gain;
  MESSAGE("stable linear: F(0.5) " << best.F << ", gain " << g);
  CHECK(g <= kStableShiftGain);
  CHECK(g > 1.0);  // the constraint is active: the optimum sits at its boundary
  CHECK(best.F > objective_F(sacht_published_linear(), 0.5));
  CHECK(best.F < objective_F(bspline_kernel(1), 0.5));  // and still better than linear interpolation
}

TEST_CASE("stable search on the compounding model: the objective is the model, within the bound, better than its seed") {
  SearchOptions o;
  o.degree = 1;
  o.starts = 1;
  o.max_shift_gain = kStableShiftGain;
  o.compounding_objective = true;
  o.seeds = {bspline_kernel(1)};
  o.nelder_mead.max_evaluations = 1500;
  o.nelder_mead.f_tolerance = 1e-8;
  const LocalOptimum best = minimize_F(o, 0.5).front();
  const double c = compounding_error(ErrorKernel(best.kernel));
  MESSAGE("compounding-stable linear: C_30 " << c << " (" << compounding_error_db(ErrorKernel(best.kernel))
                                             << " dB), linear interpolation " << compounding_error(ErrorKernel(bspline_kernel(1))));
  CHECK(best.F == doctest::Approx(c).epsilon(1e-12));  // feasible: no penalty factor
  CHECK(shift_gain(best.kernel).gain <= kStableShiftGain);
  CHECK(c < compounding_error(ErrorKernel(bspline_kernel(1))));
}
