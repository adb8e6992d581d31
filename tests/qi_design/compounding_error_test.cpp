// The compounding model (compounding_error.h) against an independent evaluation of its integral:
// kernels whose phi_qi^ and periodized |phi_qi^|^2 have closed forms (linear interpolation:
// sinc^2 and (2 + cos 2 pi w) / 3; cubic B-spline interpolation: sinc^4 / b(w) and the DTFT of the
// sampled B-spline of degree 7 over b(w)^2, b = 2/3 + 1/3 cos 2 pi w), evaluated directly (no
// table) with Gauss-Legendre in the radius, 64 angles per period of the rotations and 64 over the
// full turn for the translations, and its basic behaviour.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

#include "qi_design/baseline_kernels.h"
#include "qi_design/compounding_error.h"
#include "qi_design/objective.h"

using namespace qi_design;

namespace {

double sinc(double w) { return w == 0 ? 1.0 : std::sin(M_PI * w) / (M_PI * w); }

double reference(const std::function<double(double)>& R1, const std::function<double(double)>& T1,
                 const CompoundingModel& m) {
  std::vector<long double> x, wt;
  gauss_legendre_unit(48, &x, &wt);
  const int panels = 4, angles = 64;
  const double period = 2 * M_PI / m.steps;
  double c = 0;
  for (int p = 0; p < panels; ++p)
    for (size_t i = 0; i < x.size(); ++i) {
      const double rho = 0.5 * (p + static_cast<double>(x[i])) / panels;
      const double w_rho =
          0.5 / panels * static_cast<double>(wt[i]) * std::pow(rho, 1 - m.spectrum_exponent);
      for (int a = 0; a < angles; ++a) {
        const double a0 = period * (a + 0.5) / angles;
        double prod = 1, scattered = 0;
        for (int s = 0; s < m.steps; ++s) {
          const double wx = rho * std::cos(a0 + s * period), wy = rho * std::sin(a0 + s * period);
          const double r = R1(wx) * R1(wy);
          prod *= r;
          scattered += T1(wx) * T1(wy) - r * r;
        }
        c += w_rho * 2 * M_PI / angles * ((1 - prod) * (1 - prod) + m.scatter_weight * scattered);
      }
      for (int a = 0; a < angles; ++a) {  // translations: the full turn
        const double phi = 2 * M_PI * (a + 0.5) / angles, wx = rho * std::cos(phi),
                     wy = rho * std::sin(phi);
        const double r = R1(wx) * R1(wy), t = T1(wx) * T1(wy);
        c += m.translation_weight * w_rho * 2 * M_PI / angles *
             (std::pow(t, m.steps) - 2 * std::pow(r, m.steps) + 1);
      }
    }
  return c;
}

}  // namespace

TEST_CASE("compounding model against a direct evaluation of closed-form responses") {
  const auto linear = [](double w) { return sinc(w) * sinc(w); };
  const auto linear_total = [](double w) { return (2 + std::cos(2 * M_PI * w)) / 3; };
  const auto b = [](double w) { return 2.0 / 3 + std::cos(2 * M_PI * w) / 3; };
  const auto cubic = [&](double w) { return std::pow(sinc(w), 4) / b(w); };
  // The B-spline of degree 7 at 0, +-1, +-2, +-3: (2416, 1191, 120, 1) / 5040.
  const auto cubic_total = [&](double w) {
    const double c = std::cos(2 * M_PI * w), c2 = std::cos(4 * M_PI * w), c3 = std::cos(6 * M_PI * w);
    return (2416 + 2 * 1191 * c + 2 * 120 * c2 + 2 * c3) / 5040 / (b(w) * b(w));
  };
  for (int steps : {1, 5, 30})
    for (double beta : {0.0, 0.2, 1.0})
      for (double gamma : {0.0, 1.0}) {
        CompoundingModel m;
        m.steps = steps;
        m.scatter_weight = beta;
        m.translation_weight = gamma;
        CAPTURE(steps);
        CAPTURE(beta);
        CAPTURE(gamma);
        const double c1 = compounding_error(ErrorKernel(bspline_kernel(1)), m);
        const double c3 = compounding_error(ErrorKernel(bspline_kernel(3)), m);
        CHECK(c1 == doctest::Approx(reference(linear, linear_total, m)).epsilon(2e-3));
        CHECK(c3 == doctest::Approx(reference(cubic, cubic_total, m)).epsilon(2e-3));
      }
}

TEST_CASE("compounding model: more steps, more error; higher-degree B-spline interpolation, less") {
  CompoundingModel one, thirty;
  one.steps = 1;
  for (int n : {1, 2, 3, 5}) {
    CAPTURE(n);
    const ErrorKernel ek(bspline_kernel(n));
    CHECK(compounding_error(ek, thirty) > compounding_error(ek, one));
  }
  double prev = compounding_error_db(ErrorKernel(bspline_kernel(1)));
  for (int n : {2, 3, 4, 5}) {
    const double db = compounding_error_db(ErrorKernel(bspline_kernel(n)));
    CAPTURE(n);
    CHECK(db > prev + 0.5);
    prev = db;
  }
}

TEST_CASE("compounding model: bad model parameters are refused") {
  CompoundingModel m;
  m.steps = 0;
  CHECK_THROWS_AS(compounding_error(ErrorKernel(bspline_kernel(1)), m), std::invalid_argument);
  m = {};
  m.table = 1;
  CHECK_THROWS_AS(compounding_error(ErrorKernel(bspline_kernel(1)), m), std::invalid_argument);
}
