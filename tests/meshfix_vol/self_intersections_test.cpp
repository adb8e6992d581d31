// Self-intersection detection against an independent brute force: every pair of faces that
// share no vertex, tested with CGAL's exact triangle-triangle predicate; near pairs against
// brute-force distances.
#include <doctest/doctest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <set>

#include "meshfix_vol/self_intersections.h"
#include "meshfix_vol/shapes.h"
#include "test_meshes.h"

using namespace meshfix_vol;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

namespace {
bool share_vertex(const Eigen::MatrixXi& F, int a, int b) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (F(a, i) == F(b, j)) return true;
  return false;
}
K::Triangle_3 tri(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int f) {
  auto P = [&](int i) { return K::Point_3(V(i, 0), V(i, 1), V(i, 2)); };
  return K::Triangle_3(P(F(f, 0)), P(F(f, 1)), P(F(f, 2)));
}
std::set<std::pair<int, int>> brute_force_disjoint_pairs(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  std::set<std::pair<int, int>> out;
  for (int a = 0; a < F.rows(); ++a)
    for (int b = a + 1; b < F.rows(); ++b)
      if (!share_vertex(F, a, b) && CGAL::do_intersect(tri(V, F, a), tri(V, F, b))) out.emplace(a, b);
  return out;
}
}  // namespace

TEST_CASE("intersecting pairs of the coiled capsule equal the brute force") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  coiled_capsule(1.0, 0.3, 1.25, 0.35, 60, 8, V, F);
  SelfIntersections det(F);
  const auto pairs = det.intersecting_pairs(V);
  const auto expect = brute_force_disjoint_pairs(V, F);
  MESSAGE("coiled capsule: " << F.rows() << " faces, " << pairs.size() << " intersecting pairs");
  REQUIRE(!expect.empty());
  // A smooth tube has no intersections between neighbouring faces: every pair is vertex-disjoint.
  std::set<std::pair<int, int>> got;
  for (const auto& p : pairs) {
    CHECK(!share_vertex(F, p.first, p.second));
    got.insert(p);
  }
  CHECK(got == expect);
  CHECK(det.any(V));
  CHECK(det.contacts(V).intersecting == pairs);  // the fast path agrees with PMP

  // Uncoiled (one turn less): no pair at all.
  coiled_capsule(1.0, 0.3, 0.8, 0.35, 60, 8, V, F);
  SelfIntersections det2(F);
  CHECK(det2.intersecting_pairs(V).empty());
  CHECK(!det2.any(V));
}

TEST_CASE("a vertex pushed through the opposite side creates intersections, none before") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  meshfix_vol_test::octahedron(1.0, Eigen::RowVector3d::Zero(), V, F);
  SelfIntersections det(F);
  CHECK(det.intersecting_pairs(V).empty());
  V.row(4) << 1.5, 1.5, -0.3;  // the top vertex, pulled out sideways below the equator
  const auto pairs = det.intersecting_pairs(V);
  CHECK(!pairs.empty());
  CHECK(det.any(V));
}

TEST_CASE("near pairs: vertex-disjoint faces closer than the margin") {
  Eigen::MatrixXd A, B;
  Eigen::MatrixXi FA, FB;
  meshfix_vol_test::octahedron(1.0, Eigen::RowVector3d::Zero(), A, FA);
  meshfix_vol_test::octahedron(1.0, Eigen::RowVector3d(2.01, 0, 0), B, FB);  // 0.01 gap at the tips
  Eigen::MatrixXd V(12, 3);
  V << A, B;
  Eigen::MatrixXi F(16, 3);
  F << FA, FB.array() + 6;
  SelfIntersections det(F);
  CHECK(det.intersecting_pairs(V).empty());
  const auto near = det.near_pairs(V, 0.02);
  // The tip of A (vertex 0) is in 4 faces, the tip of B (vertex 1 of B) in 4: 16 pairs at 0.01.
  CHECK(near.size() == 16);
  for (const NearPair& p : near) CHECK(p.distance == doctest::Approx(0.01).epsilon(1e-9));
  CHECK(det.near_pairs(V, 0.005).empty());
  Eigen::Matrix3d T1, T2;
  T1 << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  T2 << 0.2, 0.2, 0.3, 0.3, 0.2, 0.3, 0.2, 0.3, 0.3;  // parallel, 0.3 above
  CHECK(triangle_distance(T1, T2) == doctest::Approx(0.3));
  T2 << 0.2, 0.2, -0.3, 0.3, 0.2, 0.3, 0.2, 0.3, 0.3;  // pierces
  CHECK(triangle_distance(T1, T2) == 0.0);
}

TEST_CASE("the single-pass contacts() equals PMP self_intersections and near_pairs()") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  meshfix_vol_test::octahedron(1.0, Eigen::RowVector3d::Zero(), V, F);
  V.row(4) << 1.5, 1.5, -0.3;
  SelfIntersections oct(F);
  CHECK(oct.contacts(V).intersecting == oct.intersecting_pairs(V));
  // Coils with random vertex jitter: many adjacent-face folds and near misses.
  coiled_capsule(1.0, 0.3, 1.3, 0.35, 80, 8, V, F);
  SelfIntersections det(F);
  srand(7);
  for (int round = 0; round < 4; ++round) {
    Eigen::MatrixXd W = V + 0.02 * round * Eigen::MatrixXd::Random(V.rows(), 3);
    const Contacts c = det.contacts(W, 0.02);
    CHECK(c.intersecting == det.intersecting_pairs(W));
    const auto near = det.near_pairs(W, 0.02);
    REQUIRE(c.near.size() == near.size());
    for (size_t i = 0; i < near.size(); ++i) {
      CHECK(c.near[i].first == near[i].first);
      CHECK(c.near[i].second == near[i].second);
    }
    MESSAGE("jitter " << 0.02 * round << ": " << c.intersecting.size() << " pairs, " << c.near.size() << " near pairs");
  }
}
