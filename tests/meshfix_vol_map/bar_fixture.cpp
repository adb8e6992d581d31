#include "bar_fixture.h"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "meshfix_vol_map/tetrahedralize_surface.h"

double BarCase::angle() const { return 2 * M_PI + overshoot; }

double BarCase::cap_to_cap_geodesic() const {
  const double ri = radius - width / 2, th = angle();
  const double planar = 2 * std::sqrt(radius * radius - ri * ri) + ri * (th - 2 * std::acos(ri / radius));
  const double rise = pitch_v0 * th / (2 * M_PI);
  return std::sqrt(planar * planar + rise * rise);
}

BarCase make_bar_case(const BarCase& p, const char* switches) {
  BarCase c = p;
  const double length = c.radius * c.angle();
  c.bar = meshfix_vol_map::make_bar_surface(length, c.width, c.along, c.across);
  c.V0 = meshfix_vol_map::bend_bar(c.bar.P, c.radius, c.pitch_v0);
  c.U0 = meshfix_vol_map::bend_bar(c.bar.P, c.radius, c.pitch_u0);
  std::string error;
  REQUIRE_MESSAGE(meshfix_vol_map::tetrahedralize_surface(c.U0, c.bar.F, switches, c.TU, c.TT, error), error);
  REQUIRE(c.TU.rows() >= c.U0.rows());
  REQUIRE((c.TU.topRows(c.U0.rows()).array() == c.U0.array()).all());
  return c;
}
