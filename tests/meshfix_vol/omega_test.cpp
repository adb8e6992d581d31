// Ω as meshfix-vol uses it (#16 follow-ups): the direct shortcut when the boundary placed at V_0
// already gives positive tets, and the failure hint that depends on whether Ω was progressing.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstring>
#include <string>

#include "meshfix_vol/crumpled_vertices.h"
#include "meshfix_vol/shapes.h"
#include "meshfix_vol_map/check_volume_mesh.h"
#include "meshfix_vol_map/exact_orientation.h"
#include "meshfix_vol_map/map_to_input.h"
#include "meshfix_vol_map/omega_budget_hint.h"
#include "meshfix_vol_map/tetrahedralize_surface.h"
#include "repair_cases.h"

using namespace meshfix_vol_map;

TEST_CASE("Ω takes the boundary at V_0 at once when its tets are already positive (exact), and only then") {
  Eigen::MatrixXd V, U, V0;
  Eigen::MatrixXi F, T;
  meshfix_vol::pulled_through_sphere(0.0, 10, 12, V, F);
  std::string error;
  REQUIRE_MESSAGE(tetrahedralize_surface(V, F, "pq2.0Y", U, T, error), error);
  const Eigen::Index n = V.rows();
  // V_0 = U_0 up to rounding (fandisk_large: 8e-15): the end state is valid as it is.
  V0 = V;
  for (Eigen::Index i = 0; i < n; ++i) V0(i, i % 3) += 1e-14 * (i % 2 ? 1 : -1);
  Eigen::MatrixXd end = U;
  end.topRows(n) = V0;
  REQUIRE(count_nonpositive_tets(end, T) == 0);
  MapToInputOptions o;
  o.dihedral_sweeps = 0;
  o.polish_iterations = 0;
  const MapToInputResult r = map_to_input(U, T, V0, F, o);
  CHECK(r.valid);
  CHECK(r.path == "direct");
  CHECK(r.steps == 0);
  CHECK(r.reached == 1.0);
  CHECK(std::memcmp(Eigen::MatrixXd(r.TV.topRows(n)).data(), V0.data(), sizeof(double) * V0.size()) == 0);
  CHECK(check_volume_mesh(r.TV, r.T, V0, F).valid);  // the independent validator agrees

  // A boundary vertex pushed in past the interior: the end state has inverted tets, so Ω must
  // walk the path (never "direct"), and its result is valid only if the validator says so.
  V0 = V;
  V0.row(0) *= 0.2;
  end.topRows(n) = V0;
  REQUIRE(count_nonpositive_tets(end, T) > 0);
  const MapToInputResult w = map_to_input(U, T, V0, F, o);
  CHECK(w.path != "direct");
  CHECK(w.steps > 0);
  CHECK(w.valid == check_volume_mesh(w.TV, w.T, V0, F).valid);
}

// A crumpled vertex (crumpled_vertices.h) in V_0: refused at once with the vertex named; and
// with the refusal off, Ω finds no valid map either (none exists: none of the 133 corpus models
// that map has such a vertex).
TEST_CASE("Ω refuses a V_0 with a crumpled vertex, which no locally injective map keeps") {
  Eigen::MatrixXd V, U, V0;
  Eigen::MatrixXi F, T;
  const int v = meshfix_vol_test::crumpled_sphere(1.0, V0, F, &V);  // two ring neighbours swap places
  REQUIRE(v >= 0);
  std::string error;
  REQUIRE_MESSAGE(tetrahedralize_surface(V, F, "pq2.0Y", U, T, error), error);
  REQUIRE(meshfix_vol::crumpled_vertices(V, F).empty());
  const std::vector<int> crumpled = meshfix_vol::crumpled_vertices(V0, F);
  REQUIRE(std::find(crumpled.begin(), crumpled.end(), v) != crumpled.end());
  MapToInputOptions o;
  o.check_negative_winding = false;  // the crumpled-vertex refusal itself, whatever the winding
  o.max_seconds = 2;
  o.dihedral_sweeps = 0;
  const MapToInputResult r = map_to_input(U, T, V0, F, o);
  CHECK_FALSE(r.valid);
  CHECK(r.crumpled_vertices == crumpled);
  CHECK(r.message.find("no valid map exists: V_0 has " + std::to_string(crumpled.size()) + " crumpled vert") != std::string::npos);
  CHECK(r.message.find(std::to_string(v)) != std::string::npos);
  CHECK(r.steps == 0);
  o.check_crumpled_vertices = false;
  const MapToInputResult tried = map_to_input(U, T, V0, F, o);
  CHECK_FALSE(tried.valid);
  CHECK_FALSE(check_volume_mesh(tried.TV, tried.T, V0, F).valid);
}

// The hint reads the result only (no clock): made-up results stand for the two situations.
TEST_CASE("'try a larger --omega-seconds' only when Ω was still progressing at its budget") {
  MapToInputResult r;
  r.message = "map_to_input: no locally injective map found: time budget of 60 s exhausted (reached s = 0.406)";
  r.reached = 0.406;
  r.seconds = 60.2;
  r.last_advance_seconds = 58.0;  // s still rising in the last tenth of the budget
  CHECK(omega_budget_hint(r, 60).find("still progressing") != std::string::npos);
  CHECK(omega_budget_hint(r, 60).find("try a larger --omega-seconds") != std::string::npos);
  r.last_advance_seconds = 12.0;  // the model: s = 0.58 in 12 s, then a crawl
  const std::string stalled = omega_budget_hint(r, 60);
  CHECK(stalled.find("stalled at s = 0.406") != std::string::npos);
  CHECK(stalled.find("last 48 s of 60 s") != std::string::npos);
  CHECK(stalled.find("try a larger") == std::string::npos);
  CHECK(stalled.find("--max-volume") != std::string::npos);
  r.seconds = 0.01;  // a budget too small for a single step is no stall
  r.last_advance_seconds = 0.0;
  CHECK(omega_budget_hint(r, 1e-9).find("try a larger --omega-seconds") != std::string::npos);
  // Failures that are not the budget say why themselves; a valid map needs no hint.
  r.message = "map_to_input: no locally injective map found: stalled at s = 0.4 after 30 refinements";
  CHECK(omega_budget_hint(r, 60).empty());
  r.message.clear();
  r.valid = true;
  CHECK(omega_budget_hint(r, 60).empty());
}
