#include "qi_design/compounding_error.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace qi_design {

double compounding_error(const ErrorKernel& ek, const CompoundingModel& m) {
  if (m.steps < 1 || m.radii < 1 || m.angles < 1 || m.table < 2)
    throw std::invalid_argument(
        "compounding_error: steps, radii and angles must be >= 1, table >= 2");
  const int n = m.table;
  // phi_qi^(w) and sum_k |phi_qi^(w + k)|^2 = q^(w)^2 a^(w) (Poisson: a^ is the periodized
  // |phi^|^2), both even; |w| <= 1/2 here.
  std::vector<double> tab(n), tot(n);
  for (int i = 0; i < n; ++i) {
    const long double w = 0.5L * i / (n - 1), q = ek.q_hat(w);
    tab[i] = static_cast<double>(q * ek.phi_hat(w));
    tot[i] = static_cast<double>(q * q * ek.a_hat(w));
  }
  const double scale = 2.0 * (n - 1);
  auto lookup = [&](const std::vector<double>& t, double w) {
    const double x = std::min(std::fabs(w) * scale, n - 1.0);
    const int i = std::min(static_cast<int>(x), n - 2);
    const double f = x - i;
    return t[i] + f * (t[i + 1] - t[i]);
  };
  const double period = 2 * M_PI / m.steps, dr = 0.5 / m.radii;
  const int angles = (m.angles + m.steps - 1) / m.steps;  // per period, m.angles over the full turn
  // The directions of every (angle, step) pair, once: the radii scale them.
  std::vector<double> cx(static_cast<size_t>(angles) * m.steps), sy(cx.size());
  for (int ia = 0; ia < angles; ++ia)
    for (int s = 0; s < m.steps; ++s) {
      const double a = period * (ia + 0.5) / angles + s * period;
      cx[ia * m.steps + s] = std::cos(a), sy[ia * m.steps + s] = std::sin(a);
    }
  // The translation part is even in w_x and w_y: a quarter turn of angles.
  const int quarter = (m.angles + 3) / 4;
  std::vector<double> qx(static_cast<size_t>(quarter)), qy(qx.size());
  for (int ia = 0; ia < quarter; ++ia) {
    const double a = 0.5 * M_PI * (ia + 0.5) / quarter;
    qx[static_cast<size_t>(ia)] = std::cos(a), qy[static_cast<size_t>(ia)] = std::sin(a);
  }
  double c = 0;
  for (int ir = 0; ir < m.radii; ++ir) {
    const double rho = (ir + 0.5) * dr, spectrum = std::pow(rho, 1 - m.spectrum_exponent);
    const double weight = 2 * M_PI * spectrum * dr / angles;  // rho d(rho) d(angle)
    for (int ia = 0; ia < angles; ++ia) {
      double p = 1, scattered = 0;
      for (int s = 0; s < m.steps; ++s) {
        const double wx = rho * cx[ia * m.steps + s], wy = rho * sy[ia * m.steps + s];
        const double r = lookup(tab, wx) * lookup(tab, wy);
        p *= r;
        scattered += lookup(tot, wx) * lookup(tot, wy) - r * r;
      }
      c += weight * ((1 - p) * (1 - p) + m.scatter_weight * scattered);
    }
    if (m.translation_weight > 0) {
      // n translations by independent uniform offsets returning to the start: the expected
      // squared error at w is exactly E|prod G|^2 - 2 Re E prod G + 1 = T^n - 2 R^n + 1.
      for (int ia = 0; ia < quarter; ++ia) {
        const double wx = rho * qx[static_cast<size_t>(ia)], wy = rho * qy[static_cast<size_t>(ia)];
        const double r = lookup(tab, wx) * lookup(tab, wy), t = lookup(tot, wx) * lookup(tot, wy);
        c += m.translation_weight * 2 * M_PI * spectrum * dr / quarter *
             (std::pow(t, m.steps) - 2 * std::pow(r, m.steps) + 1);
      }
    }
  }
  return c;
}

double compounding_error_db(const ErrorKernel& ek, const CompoundingModel& m) {
  return -10 * std::log10(compounding_error(ek, m));
}

}  // namespace qi_design
