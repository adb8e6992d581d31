// Applications (thesis §5.5) on the bent bar whose ends interpenetrate: on meshfix-vol's
// consistently overlapping mesh the volumetric geodesic distance between the two ends follows the
// bar (within 15% of the analytic shortest path inside it), while on the mesh of positive winding
// number, which glues the overlap, it is about the straight-line distance between them.
// Biharmonic weights separate the overlapping ends on the first mesh and mix them on the second.
#include <doctest/doctest.h>

#include <cmath>

#include "bar_fixture.h"
#include "meshfix_vol_map/biharmonic_weights.h"
#include "meshfix_vol_map/heat_geodesic.h"
#include "meshfix_vol_map/map_to_input.h"
#include "meshfix_vol_map/positive_winding_number_mesh.h"
#include "meshfix_vol_map/tetrahedralize_surface.h"

using namespace meshfix_vol_map;

namespace {
struct Meshes {
  BarCase c;
  Eigen::MatrixXd TV, GV;  // Ω mesh, glued mesh
  Eigen::MatrixXi T, GT;
  std::vector<int> to_glued;
};
const Meshes& meshes() {
  static const Meshes m = [] {
    Meshes r;
    // finer than the map suites' bar: the heat method's error shrinks with the edge length
    BarCase p;
    p.along = 100;
    p.across = 4;
    r.c = make_bar_case(p);
    const MapToInputResult res = map_to_input(r.c.TU, r.c.TT, r.c.V0, r.c.bar.F);
    REQUIRE_MESSAGE(res.valid, res.message);
    r.TV = res.TV;
    r.T = res.T;
    std::string error;
    REQUIRE_MESSAGE(positive_winding_number_mesh(r.c.V0, r.c.bar.F, r.GV, r.GT, r.to_glued, error), error);
    return r;
  }();
  return m;
}
std::vector<int> cap_vertices(const BarCase& c, bool start) {
  const double x = start ? 0.0 : c.bar.P.col(0).maxCoeff();
  std::vector<int> v;
  for (Eigen::Index i = 0; i < c.bar.P.rows(); ++i)
    if (c.bar.P(i, 0) == x) v.push_back(static_cast<int>(i));
  return v;
}
}  // namespace

TEST_CASE("heat geodesic on a straight bar matches the Euclidean distance") {
  const BarSurface bar = make_bar_surface(10, 1, 30, 2);
  Eigen::MatrixXd TV;
  Eigen::MatrixXi T;
  std::string error;
  REQUIRE(tetrahedralize_surface(bar.P, bar.F, "pq1.5Y", TV, T, error));
  const Eigen::VectorXd d = heat_geodesic(TV, T, {bar.cap_start_center});
  REQUIRE(d.size() == TV.rows());
  CHECK(d(bar.cap_start_center) == 0.0);
  CHECK(d(bar.cap_end_center) == doctest::Approx(10.0).epsilon(0.05));
  // Everywhere within 10% (plus a cell) of the straight-line distance.
  for (Eigen::Index i = 0; i < TV.rows(); ++i) {
    const double e = (TV.row(i) - TV.row(bar.cap_start_center)).norm();
    CHECK(std::abs(d(i) - e) < 0.1 * e + 0.4);
  }
  CHECK(heat_geodesic(TV, T, {}).size() == 0);
  CHECK(heat_geodesic(TV, T, {-1}).size() == 0);
}

TEST_CASE("volumetric geodesic between the interpenetrating ends: Ω mesh follows the bar, glued mesh does not") {
  const Meshes& m = meshes();
  const int a = m.c.bar.cap_start_center, b = m.c.bar.cap_end_center;
  const double along = m.c.cap_to_cap_geodesic();
  const double straight = (m.c.V0.row(a) - m.c.V0.row(b)).norm();
  const Eigen::VectorXd d = heat_geodesic(m.TV, m.T, {a});
  REQUIRE(d.size() == m.TV.rows());
  REQUIRE(m.to_glued[a] >= 0);
  REQUIRE(m.to_glued[b] >= 0);
  const Eigen::VectorXd g = heat_geodesic(m.GV, m.GT, {m.to_glued[a]});
  REQUIRE(g.size() == m.GV.rows());
  MESSAGE("along the bar " << along << ", straight " << straight << ", Ω mesh " << d(b)
                           << ", glued mesh " << g(m.to_glued[b]));
  CHECK(std::abs(d(b) - along) < 0.15 * along);
  CHECK(g(m.to_glued[b]) < 0.2 * along);
  CHECK(std::abs(g(m.to_glued[b]) - straight) < 0.35 * straight + 0.3);
}

TEST_CASE("biharmonic weights: Dirichlet values hold, partition of unity, overlap kept apart") {
  const Meshes& m = meshes();
  const std::vector<int> ha = cap_vertices(m.c, true), hb = cap_vertices(m.c, false);
  REQUIRE(ha.size() == 25);
  const Eigen::MatrixXd W = biharmonic_weights(m.TV, m.T, {ha, hb});
  REQUIRE(W.rows() == m.TV.rows());
  REQUIRE(W.cols() == 2);
  for (int v : ha) CHECK(W(v, 0) == 1.0);
  for (int v : hb) CHECK(W(v, 0) == 0.0);
  CHECK((W.rowwise().sum().array() - 1).abs().maxCoeff() < 1e-8);
  // Two surface vertices that overlap in space: one near the start (x = 0.25 R), one near the
  // end (x = (2π + 0.25) R). The bar carries the weight from 1 to 0 between them.
  const double R = m.c.radius, xs = 0.25 * R, xe = (2 * M_PI + 0.25) * R;
  int vs = -1, ve = -1;
  for (Eigen::Index i = 0; i < m.c.bar.P.rows(); ++i) {
    if (vs < 0 || std::abs(m.c.bar.P(i, 0) - xs) < std::abs(m.c.bar.P(vs, 0) - xs)) vs = static_cast<int>(i);
    if (ve < 0 || std::abs(m.c.bar.P(i, 0) - xe) < std::abs(m.c.bar.P(ve, 0) - xe)) ve = static_cast<int>(i);
  }
  MESSAGE("Ω mesh: w_start " << W(vs, 0) << " at the start, " << W(ve, 0) << " at the overlapping end");
  CHECK(W(vs, 0) > 0.8);
  CHECK(W(ve, 0) < 0.2);
  // On the glued mesh the same two places get similar weights: the overlap is fused.
  std::vector<int> ga, gb;
  for (int v : ha) ga.push_back(m.to_glued[v]);
  for (int v : hb) gb.push_back(m.to_glued[v]);
  const Eigen::MatrixXd GW = biharmonic_weights(m.GV, m.GT, {ga, gb});
  REQUIRE(GW.rows() == m.GV.rows());
  REQUIRE(m.to_glued[vs] >= 0);
  REQUIRE(m.to_glued[ve] >= 0);
  const double gs = GW(m.to_glued[vs], 0), ge = GW(m.to_glued[ve], 0);
  MESSAGE("glued mesh: w_start " << gs << " at the start, " << ge << " at the overlapping end");
  CHECK(std::abs(gs - ge) < 0.35);
  CHECK(biharmonic_weights(m.TV, m.T, {ha, ha}).size() == 0);  // overlapping handles refused
}
