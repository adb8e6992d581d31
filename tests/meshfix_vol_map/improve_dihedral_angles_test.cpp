// improve_dihedral_angles: raises the smallest dihedral angle of Ω's output, never lowers it,
// keeps the mesh valid (independent validator) and the fixed vertices bit-identical.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "bar_fixture.h"
#include "meshfix_vol_map/check_volume_mesh.h"
#include "meshfix_vol_map/improve_dihedral_angles.h"
#include "meshfix_vol_map/map_to_input.h"

using namespace meshfix_vol_map;

TEST_CASE("tet_min_dihedral_deg: regular tet and a flat sliver") {
  const Eigen::Vector3d a(1, 1, 1), b(1, -1, -1), c(-1, 1, -1), d(-1, -1, 1);
  CHECK(tet_min_dihedral_deg(a, b, c, d) == doctest::Approx(std::acos(1.0 / 3) * 180 / M_PI));
  const Eigen::Vector3d p(0, 0, 0), q(1, 0, 0), r(0, 1, 0), s(1, 1, 1e-3);
  CHECK(tet_min_dihedral_deg(p, q, r, s) < 0.2);
}

TEST_CASE("improve_dihedral_angles on the map of the interpenetrating bar") {
  const BarCase c = make_bar_case();
  MapToInputOptions opt;
  opt.dihedral_sweeps = 0;  // the raw map
  const MapToInputResult raw = map_to_input(c.TU, c.TT, c.V0, c.bar.F, opt);
  REQUIRE(raw.valid);
  const VolumeMeshCheck before = check_volume_mesh(raw.TV, raw.T, c.V0, c.bar.F);
  REQUIRE(before.valid);
  // A vertex pushed close to the face opposite to it in one of its tets makes a sliver.
  Eigen::MatrixXd X = raw.TV;
  const int n = static_cast<int>(c.V0.rows());
  Eigen::Index worst_tet = -1;
  for (Eigen::Index t = 0; t < raw.T.rows() && worst_tet < 0; ++t)
    if (raw.T(t, 0) >= n) worst_tet = t;
  REQUIRE(worst_tet >= 0);
  {
    const int v = raw.T(worst_tet, 0);
    const Eigen::Vector3d a = X.row(raw.T(worst_tet, 1)), b = X.row(raw.T(worst_tet, 2)),
                          d = X.row(raw.T(worst_tet, 3));
    const Eigen::Vector3d centre = (a + b + d) / 3, p = X.row(v);
    for (double f = 0.9; f > 0; f -= 0.1) {  // as close as the star stays positive
      Eigen::MatrixXd Y = X;
      Y.row(v) = (centre + 0.05 * (p - centre)).transpose() * f + p.transpose() * (1 - f);
      if (check_volume_mesh(Y, raw.T, c.V0, c.bar.F).valid) {
        X = Y;
        break;
      }
    }
  }
  const VolumeMeshCheck perturbed = check_volume_mesh(X, raw.T, c.V0, c.bar.F);
  REQUIRE(perturbed.valid);
  const ImproveDihedralStats st = improve_dihedral_angles(X, raw.T, n);
  const VolumeMeshCheck after = check_volume_mesh(X, raw.T, c.V0, c.bar.F);
  MESSAGE("min dihedral: map " << before.min_dihedral_deg << ", perturbed " << perturbed.min_dihedral_deg
                               << ", improved " << after.min_dihedral_deg << " (" << st.moves << " moves, "
                               << st.sweeps << " sweeps)");
  CHECK(after.valid);
  CHECK(after.inverted() == 0);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) CHECK(std::memcmp(&X(i, k), &raw.TV(i, k), sizeof(double)) == 0);
  CHECK(st.min_before_deg == doctest::Approx(perturbed.min_dihedral_deg).epsilon(1e-6));
  CHECK(after.min_dihedral_deg == doctest::Approx(st.min_after_deg).epsilon(1e-6));
  CHECK(after.min_dihedral_deg >= before.min_dihedral_deg);  // the sliver is gone, and more
  CHECK(after.min_dihedral_deg > 2 * perturbed.min_dihedral_deg);
  // Through map_to_input (on by default): the same validity, the reported angles are the
  // validator's.
  const MapToInputResult smoothed = map_to_input(c.TU, c.TT, c.V0, c.bar.F);
  REQUIRE(smoothed.valid);
  const VolumeMeshCheck s = check_volume_mesh(smoothed.TV, smoothed.T, c.V0, c.bar.F);
  CHECK(s.valid);
  CHECK(smoothed.min_dihedral_before_deg == doctest::Approx(before.min_dihedral_deg).epsilon(1e-6));
  CHECK(smoothed.min_dihedral_deg == doctest::Approx(s.min_dihedral_deg).epsilon(1e-6));
  CHECK(s.min_dihedral_deg > before.min_dihedral_deg);
}
