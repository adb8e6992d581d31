// Ω (map_to_input) on bent bars whose ends interpenetrate: the result must satisfy every
// requirement, checked by the independent validator and directly (bit-identical boundary, exact
// positivity through CGAL in the validator); bad calls and exhausted budgets must say so.
#include <doctest/doctest.h>

#include <cstdio>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "../meshfix_vol/solid_angle_winding.h"
#include "bar_fixture.h"
#include "meshfix_vol/shapes.h"
#include "meshfix_vol_map/boundary_path.h"
#include "meshfix_vol_map/check_volume_mesh.h"
#include "meshfix_vol_map/exact_orientation.h"
#include "meshfix_vol_map/map_to_input.h"
#include "meshfix_vol_map/split_boundary_only_elements.h"
#include "meshfix_vol_map/tetrahedralize_surface.h"

using namespace meshfix_vol_map;
using meshfix_vol_test::solid_angle_winding;

namespace {
bool bit_identical(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return A.rows() == B.rows() && A.cols() == B.cols() &&
         std::memcmp(A.data(), B.data(), sizeof(double) * A.size()) == 0;
}
}  // namespace

TEST_CASE("the bent bar input really self-intersects at V0 and not at U0") {
  const BarCase c = make_bar_case();
  // The straight-through tets of U0 placed at V0 positions (interior vertices kept) are not all
  // positive: the naive map is invalid, so the test below is not trivial.
  Eigen::MatrixXd naive = c.TU;
  naive.topRows(c.V0.rows()) = c.V0;
  CHECK(count_nonpositive_tets(naive, c.TT) > 0);
  const VolumeMeshCheck u = check_volume_mesh(c.TU, c.TT, c.U0, c.bar.F);
  CHECK(u.valid);
}

TEST_CASE("split_boundary_only_elements leaves no tet and no interior face without a free vertex") {
  BarCase c = make_bar_case();
  const int n = static_cast<int>(c.V0.rows());
  Eigen::MatrixXd U = c.TU;
  Eigen::MatrixXi T = c.TT;
  const BoundarySplitStats st = split_boundary_only_elements(U, T, n, c.bar.F);
  MESSAGE("boundary-only tets " << st.boundary_only_tets_before << ", split edges " << st.split_edges
                                << ", split faces " << st.split_faces);
  CHECK(st.boundary_only_tets_before > 0);  // TetGen -Y on a thin bar makes them
  CHECK(st.boundary_only_tets_after == 0);
  CHECK(st.nonpositive_pieces == 0);
  CHECK(bit_identical(U.topRows(n), c.U0));
  const VolumeMeshCheck v = check_volume_mesh(U, T, c.U0, c.bar.F);  // still a valid mesh of U0
  CHECK(v.valid);
  for (Eigen::Index t = 0; t < T.rows(); ++t) CHECK((T.row(t).array() >= n).any());
}

TEST_CASE("map_to_input maps the U0 bar onto the interpenetrating V0 bar") {
  const BarCase c = make_bar_case();
  MapToInputOptions opt;
  opt.max_seconds = 60;
  const MapToInputResult r = map_to_input(c.TU, c.TT, c.V0, c.bar.F, opt);
  MESSAGE("valid " << r.valid << " " << r.message << " s=" << r.reached << " steps " << r.steps
                   << " slim " << r.slim_iterations << " refinements " << r.refinements << " tets "
                   << r.T.rows() << " seconds " << r.seconds << " energy " << r.energy);
  REQUIRE(r.valid);
  CHECK(r.inverted == 0);
  CHECK(r.reached == 1.0);
  CHECK(bit_identical(r.TV.topRows(c.V0.rows()), c.V0));
  const VolumeMeshCheck v = check_volume_mesh(r.TV, r.T, c.V0, c.bar.F);
  CHECK(v.valid);
  CHECK(v.inverted() == 0);
  CHECK(v.max_boundary_deviation == 0.0);
  CHECK(v.min_dihedral_deg > 1.0);
}

// Why an input with a region of negative winding number has no valid output (meshfix-vol's
// check rejects it): in a tet mesh with positive tets whose boundary is V0, every point off the
// surface lies in exactly as many tets as V0's winding number around it (the degree of the
// map). Measured on Ω's result for the bar whose ends overlap (winding 2 there).
TEST_CASE("every point lies in as many tets of the map as the input winds around it") {
  const BarCase c = make_bar_case();
  MapToInputOptions opt;
  opt.max_seconds = 60;
  const MapToInputResult r = map_to_input(c.TU, c.TT, c.V0, c.bar.F, opt);
  REQUIRE(r.valid);
  const Eigen::Vector3d lo = c.V0.colwise().minCoeff(), hi = c.V0.colwise().maxCoeff();
  std::vector<Eigen::Vector3d> tlo(r.T.rows()), thi(r.T.rows());
  for (Eigen::Index t = 0; t < r.T.rows(); ++t) {
    tlo[t] = thi[t] = r.TV.row(r.T(t, 0)).transpose();
    for (int k = 1; k < 4; ++k) {
      tlo[t] = tlo[t].cwiseMin(r.TV.row(r.T(t, k)).transpose());
      thi[t] = thi[t].cwiseMax(r.TV.row(r.T(t, k)).transpose());
    }
  }
  unsigned state = 12345;
  auto uniform = [&] { return (state = state * 1664525u + 1013904223u) / 4294967296.0; };
  int counted = 0, overlapping = 0, mismatches = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d p(lo(0) + uniform() * (hi(0) - lo(0)), lo(1) + uniform() * (hi(1) - lo(1)),
                            lo(2) + uniform() * (hi(2) - lo(2)));
    const double w = solid_angle_winding(c.V0, c.bar.F, p);
    if (std::abs(w - std::round(w)) > 1e-6) continue;  // on the surface (not the case in practice)
    int inside = 0;
    bool on_face = false;
    for (Eigen::Index t = 0; t < r.T.rows() && !on_face; ++t) {
      if ((p.array() < tlo[t].array()).any() || (p.array() > thi[t].array()).any()) continue;
      Eigen::Vector3d q[4];
      for (int k = 0; k < 4; ++k) q[k] = r.TV.row(r.T(t, k)).transpose();
      int signs = 0;
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3d s[4] = {q[0], q[1], q[2], q[3]};
        s[k] = p;
        const int o = orient3d_exact(s[0], s[1], s[2], s[3]);
        on_face = on_face || o == 0;
        signs += o > 0;
      }
      inside += signs == 4;
    }
    if (on_face) continue;
    ++counted;
    overlapping += inside == 2;
    mismatches += inside != static_cast<int>(std::lround(w));
  }
  MESSAGE(counted << " points, " << overlapping << " in the overlap of the ends (winding 2)");
  CHECK(counted > 2900);
  CHECK(overlapping > 0);
  CHECK(mismatches == 0);
}

// The flying saucer of thesis Fig. 5.16 (the sphere's top pulled through its bottom): a region of
// winding number -1, so no map exists (see the test above); map_to_input must say so at once,
// not spend its budget, and return U_0's tets with the boundary at V_0 as the best attempt.
TEST_CASE("map_to_input refuses a V0 that encloses negative winding, at once") {
  Eigen::MatrixXd U0, V0, TV;
  Eigen::MatrixXi F, F2, T;
  meshfix_vol::pulled_through_sphere(0.0, 16, 16, U0, F);  // the sphere itself
  meshfix_vol::pulled_through_sphere(2.6, 16, 16, V0, F2);
  REQUIRE(F == F2);
  std::string error;
  REQUIRE(tetrahedralize_surface(U0, F, "pq1.5Y", TV, T, error));
  MapToInputOptions opt;
  opt.max_seconds = 600;
  const MapToInputResult r = map_to_input(TV, T, V0, F, opt);
  MESSAGE(r.message);
  CHECK_FALSE(r.valid);
  CHECK(r.message.find("no valid map exists: V_0 encloses a region of winding number -1") != std::string::npos);
  // "At once" counted, not timed: no step of the map was taken (a wall-clock bound would say how
  // fast the machine is; the budget above is 600 s, so a search that ran would show steps).
  CHECK(r.steps == 0);
  CHECK(r.slim_iterations == 0);
  CHECK(bit_identical(r.TV.topRows(V0.rows()), V0));
  const VolumeMeshCheck v = check_volume_mesh(r.TV, r.T, V0, F);
  CHECK_FALSE(v.valid);
  CHECK(v.inverted() == r.inverted);
  CHECK(r.inverted > 0);
}

TEST_CASE("map_to_input on a bar bent from a gentle arc: harder homotopy, still valid") {
  BarCase p;
  p.pitch_u0 = 2.0;
  BarCase c = make_bar_case(p);
  // Re-bend U0 to 60% of the angle at a larger radius (same length): the map now has to rotate
  // the far end by about 2.7 radians.
  const double length = c.radius * c.angle();
  c.U0 = bend_bar(c.bar.P, length / (0.6 * c.angle()), 2.0);
  std::string error;
  REQUIRE(tetrahedralize_surface(c.U0, c.bar.F, "pq1.5Y", c.TU, c.TT, error));
  const MapToInputResult r = map_to_input(c.TU, c.TT, c.V0, c.bar.F);
  MESSAGE("steps " << r.steps << " slim " << r.slim_iterations << " refinements " << r.refinements
                   << " seconds " << r.seconds);
  REQUIRE_MESSAGE(r.valid, r.message);
  const VolumeMeshCheck v = check_volume_mesh(r.TV, r.T, c.V0, c.bar.F);
  CHECK(v.valid);
  CHECK(bit_identical(r.TV.topRows(c.V0.rows()), c.V0));
}

TEST_CASE("map_to_input reports an exhausted budget with the best attempt, never a silent result") {
  const BarCase c = make_bar_case();
  MapToInputOptions opt;
  opt.max_steps = 1;  // one boundary step cannot reach V0 from U0 here
  const MapToInputResult r = map_to_input(c.TU, c.TT, c.V0, c.bar.F, opt);
  CHECK_FALSE(r.valid);
  CHECK(r.message.find("step budget") != std::string::npos);
  CHECK(r.reached < 1.0);
  // The best attempt has the boundary at V0 and its inverted tets are counted exactly.
  CHECK(bit_identical(r.TV.topRows(c.V0.rows()), c.V0));
  CHECK(r.inverted == count_nonpositive_tets(r.TV, r.T));
  CHECK(r.inverted > 0);
  CHECK_FALSE(check_volume_mesh(r.TV, r.T, c.V0, c.bar.F).valid);
  CHECK(invalid_output_path("out/bar.mesh") == "out/bar.invalid.mesh");
  CHECK(invalid_output_path("a.b/bar") == "a.b/bar.invalid");
}

TEST_CASE("map_to_input refuses malformed calls with a reason") {
  const BarCase c = make_bar_case();
  Eigen::MatrixXi flipped = c.TT;
  std::swap(flipped(0, 0), flipped(0, 1));
  MapToInputResult r = map_to_input(c.TU, flipped, c.V0, c.bar.F);
  CHECK_FALSE(r.valid);
  CHECK(r.message.find("not positive") != std::string::npos);
  Eigen::MatrixXi fewer = c.bar.F.topRows(c.bar.F.rows() - 1);
  r = map_to_input(c.TU, c.TT, c.V0, fewer);
  CHECK_FALSE(r.valid);
  CHECK(r.message.find("does not conform") != std::string::npos);
  r = map_to_input(c.TU.topRows(10), c.TT, c.V0, c.bar.F);
  CHECK_FALSE(r.valid);
}

TEST_CASE("a straight bar maps onto the ring: the far end turns by 2π + 0.5") {
  BarCase c = make_bar_case();
  c.U0 = c.bar.P;  // the unbent bar
  std::string error;
  REQUIRE(tetrahedralize_surface(c.U0, c.bar.F, "pq1.5Y", c.TU, c.TT, error));
  // The straight path crushes boundary triangles on the way; the rotation-aware one keeps them.
  const BoundaryPath rot(c.U0, c.V0, c.bar.F, true), straight(c.U0, c.V0, c.bar.F, false);
  MESSAGE("worst area ratio: rotation-aware " << rot.worst_area_ratio(c.bar.F) << ", straight "
                                              << straight.worst_area_ratio(c.bar.F));
  CHECK(rot.worst_area_ratio(c.bar.F) > 0.7);
  CHECK(straight.worst_area_ratio(c.bar.F) < 0.1);
  CHECK(rot.max_rotation() > 2 * M_PI);  // unwrapped past a full turn
  CHECK(rot.max_edge_rotation_jump() < 0.5);
  // Endpoints are copies.
  CHECK(bit_identical(rot.at(0), c.U0));
  CHECK(bit_identical(rot.at(1), c.V0));
  MapToInputOptions opt;
  opt.max_seconds = 60;
  const MapToInputResult r = map_to_input(c.TU, c.TT, c.V0, c.bar.F, opt);
  MESSAGE("rotation-aware path: steps " << r.steps << " seconds " << r.seconds);
  REQUIRE_MESSAGE(r.valid, r.message);
  CHECK(r.path == "rotation-aware");
  CHECK(check_volume_mesh(r.TV, r.T, c.V0, c.bar.F).valid);
  // The straight path collapses the turning bar and must fail, loudly.
  opt.path = BoundaryPathKind::straight;
  opt.max_seconds = 10;
  opt.max_refinements = 3;
  const MapToInputResult s = map_to_input(c.TU, c.TT, c.V0, c.bar.F, opt);
  CHECK_FALSE(s.valid);
  CHECK(s.path == "straight");
  CHECK(s.message.find("no locally injective map") != std::string::npos);
  CHECK(s.inverted > 0);
}

TEST_CASE("deformed and coarse (decimated-like) interpenetrating bars") {
  SUBCASE("smooth displacement field on top of the bend") {
    BarCase c = make_bar_case();
    for (Eigen::Index i = 0; i < c.V0.rows(); ++i) {
      const Eigen::RowVector3d p = c.V0.row(i);
      c.V0.row(i) += 0.15 * Eigen::RowVector3d(std::sin(1.7 * p.y()), std::sin(1.3 * p.z() + 2.1 * p.x()),
                                               std::sin(1.1 * p.x()));
    }
    const MapToInputResult r = map_to_input(c.TU, c.TT, c.V0, c.bar.F);
    REQUIRE_MESSAGE(r.valid, r.message);
    CHECK(check_volume_mesh(r.TV, r.T, c.V0, c.bar.F).valid);
  }
  SUBCASE("coarse bar: 24 segments for a full turn, long thin tets") {
    BarCase p;
    p.along = 24;
    const BarCase c = make_bar_case(p, "pY");  // no quality refinement: many boundary-only tets
    const MapToInputResult r = map_to_input(c.TU, c.TT, c.V0, c.bar.F);
    MESSAGE("surface vertices " << c.V0.rows() << ", tets " << c.TT.rows() << ", boundary-only tets " << r.boundary_only_tets << ", refinements " << r.refinements);
    REQUIRE_MESSAGE(r.valid, r.message);
    CHECK(r.boundary_only_tets > 0);
    const VolumeMeshCheck v = check_volume_mesh(r.TV, r.T, c.V0, c.bar.F);
    CHECK(v.valid);
    CHECK(bit_identical(r.TV.topRows(c.V0.rows()), c.V0));
  }
}
