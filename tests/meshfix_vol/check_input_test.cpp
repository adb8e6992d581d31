// Input checks: valid shapes pass with the right components and genus; each broken rule is
// rejected with a message that names it; negative winding (a bar bent tighter than half its
// thickness, or an inward oriented solid) is rejected as ill-posed.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "solid_angle_winding.h"
#include "meshfix_vol/check_input.h"
#include "meshfix_vol/shapes.h"
#include "meshfix_vol/tetrahedralize.h"
#include "meshfix_vol/winding_number.h"
#include "test_meshes.h"

using namespace meshfix_vol;
using meshfix_vol_test::solid_angle_winding;
using meshfix_vol_test::octahedron;
using meshfix_vol_test::torus;

TEST_CASE("valid shapes: components, genus, signed volume") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  coiled_capsule(1.0, 0.3, 1.25, 0.35, 100, 10, V, F);  // self-intersecting, valid
  InputReport r = check_input(V, F);
  CHECK(r.components == 1);
  CHECK(r.genus == std::vector<int>{0});
  CHECK(r.max_winding == 2);  // the overlapping ends
  CHECK(r.min_winding == 0);

  torus(1.0, 0.4, 24, 12, V, F);
  r = check_input(V, F);
  CHECK(r.genus == std::vector<int>{1});
  // Polyhedral volume of the torus approaches 2 pi^2 R r^2.
  CHECK(r.signed_volume[0] == doctest::Approx(2 * 9.8696044 * 0.16).epsilon(0.05));

  // Two disjoint octahedra plus a third one nested inside the first, inward oriented: a cavity.
  Eigen::MatrixXd A, B, C;
  Eigen::MatrixXi FA, FB, FC;
  octahedron(1.0, Eigen::RowVector3d(0, 0, 0), A, FA);
  octahedron(1.0, Eigen::RowVector3d(5, 0, 0), B, FB);
  octahedron(0.3, Eigen::RowVector3d(0.1, 0, 0), C, FC);
  FC.col(1).swap(FC.col(2));
  V.resize(18, 3);
  V << A, B, C;
  F.resize(24, 3);
  F << FA, FB.array() + 6, FC.array() + 12;
  r = check_input(V, F);
  CHECK(r.components == 3);
  CHECK(r.genus == std::vector<int>{0, 0, 0});
  CHECK(r.signed_volume[2] < 0);
}

TEST_CASE("winding numbers of nested and overlapping solids") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  coiled_capsule(1.0, 0.3, 1.25, 0.35, 100, 10, V, F);
  Eigen::MatrixXd P(4, 3);
  P << 1.0, 0.0, 0.175,  // between the start and the end coil 0.35 above it: inside both
      0.0, 1.0, 0.0875,  // centerline a quarter turn in: inside once
      0.0, 0.0, 0.0,     // the coil's axis: outside
      5.0, 5.0, 5.0;
  const Eigen::VectorXi W = winding_numbers(V, F, P);
  CHECK(W[0] == 2);
  CHECK(W[1] == 1);
  CHECK(W[2] == 0);
  CHECK(W[3] == 0);
}

TEST_CASE("each broken rule is rejected with its reason") {
  Eigen::MatrixXd V0;
  Eigen::MatrixXi F0;
  torus(1.0, 0.4, 16, 8, V0, F0);
  Eigen::MatrixXd V = V0;
  Eigen::MatrixXi F = F0;

  V(3, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("non-finite"), InvalidInput);
  V = V0;

  F.conservativeResize(F.rows() - 1, 3);  // a hole
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("not closed"), InvalidInput);
  F = F0;

  F.row(5) = F.row(5).reverse().eval();  // one flipped face
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("not consistently oriented"), InvalidInput);
  F = F0;

  F.conservativeResize(F.rows() + 1, 3);  // duplicate face
  F.row(F.rows() - 1) = F0.row(7).reverse();
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("duplicates face 7"), InvalidInput);
  F = F0;

  F(2, 1) = F(2, 0);
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("repeats a vertex"), InvalidInput);
  F = F0;

  V.row(F(4, 2)) = 0.5 * (V.row(F(4, 0)) + V.row(F(4, 1)));  // exactly collinear corners
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("zero area"), InvalidInput);
  V = V0;

  V.conservativeResize(V.rows() + 1, 3);
  V.row(V.rows() - 1) << 9, 9, 9;
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("used by no face"), InvalidInput);
  V = V0;

  {
    // A flat quad closed by its other diagonal on the back (what filling an open flat patch's hole
    // gives): closed, manifold, oriented, no duplicate face, but it encloses no volume. Beside the
    // torus: the message names the flat component.
    Eigen::MatrixXd Q(4, 3);
    Q << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
    Eigen::MatrixXi QF(4, 3);
    QF << 0, 1, 2, 0, 2, 3, 1, 0, 3, 1, 3, 2;
    CHECK_THROWS_WITH_AS(check_input(Q, QF), doctest::Contains("encloses no volume (signed volume 0"), InvalidInput);
    Eigen::MatrixXd VQ(V0.rows() + 4, 3);
    VQ << V0, Q.rowwise() + Eigen::RowVector3d(5, 0, 0);
    Eigen::MatrixXi FQ(F0.rows() + 4, 3);
    FQ << F0, QF.array() + static_cast<int>(V0.rows());
    const std::string names = "component 1 (from face " + std::to_string(F0.rows()) + " (";
    CHECK_THROWS_WITH_AS(check_input(VQ, FQ), doctest::Contains(names.c_str()), InvalidInput);
    // The same quad lifted into a thin tent (apex height 1e-3 of its size) is a solid.
    Q(2, 2) = 1e-3;
    QF << 0, 1, 2, 0, 2, 3, 1, 0, 3, 1, 3, 2;
    CHECK_NOTHROW(check_input(Q, QF));
  }

  // Two octahedra glued at one vertex: every edge has two faces but the vertex has two fans.
  Eigen::MatrixXd A, B;
  Eigen::MatrixXi FA, FB;
  octahedron(1.0, Eigen::RowVector3d(0, 0, 0), A, FA);
  octahedron(1.0, Eigen::RowVector3d(2, 0, 0), B, FB);  // B's vertex 1 = A's vertex 0
  Eigen::MatrixXd VV(11, 3);
  Eigen::MatrixXi FF(16, 3);
  VV << A, B.row(0), B.bottomRows(4);
  Eigen::MatrixXi FBm = FB;
  for (Eigen::Index i = 0; i < FBm.size(); ++i) {
    const int v = FB(i);
    FBm(i) = v == 1 ? 0 : v == 0 ? 6 : v + 5;
  }
  FF << FA, FBm;
  CHECK_THROWS_WITH_AS(check_input(VV, FF), doctest::Contains("vertex-manifold"), InvalidInput);

  // Two tetrahedra sharing an edge: four faces on edge (0, 1).
  Eigen::MatrixXd T(6, 3);
  T << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1;
  Eigen::MatrixXi TF(8, 3);
  TF << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2, 0, 4, 1, 0, 1, 5, 1, 4, 5, 0, 5, 4;
  CHECK_THROWS_WITH_AS(check_input(T, TF), doctest::Contains("not edge-manifold"), InvalidInput);
}

// The top of the sphere pushed through the bottom by 1-2% of the radius: the negative region is
// a flat cone next to pieces of the crossing faces only; probes at the face centroids (the
// check's former method, replayed here) all see winding >= 0, but the probes around the
// intersection segments find it.
TEST_CASE("negative winding next to pieces of crossing faces only is found") {
  for (double depth : {2.03, 2.04}) {
    Eigen::MatrixXd V;
    Eigen::MatrixXi F;
    pulled_through_sphere(depth, 24, 24, V, F);
    Eigen::MatrixXd centroid_probes(2 * F.rows(), 3);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const double h = 1e-4 * std::sqrt(0.5 * n.norm());
      centroid_probes.row(2 * f) = (a + b + c) / 3 + h * n.normalized();
      centroid_probes.row(2 * f + 1) = (a + b + c) / 3 - h * n.normalized();
    }
    CHECK(winding_numbers(V, F, centroid_probes).minCoeff() >= 0);
    CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("negative winding number (-1 at ("), InvalidInput);
    const InputReport r = check_input(V, F, /*allow_negative_winding=*/true);
    CHECK(r.min_winding == -1);
    CHECK(r.negative_winding_faces > 0);
    CHECK(solid_angle_winding(V, F, r.min_winding_point) == doctest::Approx(-1).epsilon(1e-6));
  }
}

TEST_CASE("negative winding: a side pulled through the other, or inward orientation, is ill-posed") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  pulled_through_sphere(2.6, 24, 24, V, F);
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("negative winding number (-1"), InvalidInput);
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("ill-posed"), InvalidInput);
  const InputReport allowed = check_input(V, F, /*allow_negative_winding=*/true);
  CHECK(allowed.min_winding == -1);
  CHECK(allowed.negative_winding_faces > 0);
  // Pushed in but not through: a valid (dented) sphere.
  pulled_through_sphere(1.5, 24, 24, V, F);
  CHECK_NOTHROW(check_input(V, F));

  // A bar bent tighter than half its thickness folds its inner side backwards through the bend
  // axis. In 3D with straight legs and caps that fold is covered by the legs and the regions have
  // winding numbers 0 to 4 (the probes around the intersection segments reach the sectors at the
  // bend axis; an independent solid-angle sum gives 3.0000 there), never -1: the winding test
  // cannot see it (measured here so that a change of behaviour is noticed), while a bend radius
  // above half the thickness stays at 0..1.
  bent_capsule(0.15, 0.3, 2.0, 90, 16, V, F);
  InputReport r = check_input(V, F);
  CHECK(r.min_winding == 0);
  CHECK(r.max_winding == 4);
  bent_capsule(0.45, 0.3, 2.0, 90, 16, V, F);
  r = check_input(V, F);
  CHECK(r.max_winding == 1);

  torus(1.0, 0.4, 16, 8, V, F);
  F.col(1).swap(F.col(2));
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("oriented inward"), InvalidInput);
}

// Issue #17: a coordinate of 1e9 beside unit edges crashed TetGen (SEGV in its memory pool) after
// both flows, and the message blamed the reverse flow. Such a surface is below TetGen's relative
// tolerance whatever its scale, so it is rejected at the check with that reason, and
// tetrahedralize() refuses it without running TetGen.
TEST_CASE("a surface with a vertex far beyond its edge lengths is rejected before TetGen") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  octahedron(1.0, Eigen::RowVector3d::Zero(), V, F);
  CHECK_NOTHROW(check_input(V, F));
  CHECK(edge_extent_ratio(V, F) > kMinEdgeExtentRatio);
  for (const double far : {1e9, -1e12}) {
    CAPTURE(far);
    Eigen::MatrixXd W = V;
    W(0, 0) = far;
    CHECK(edge_extent_ratio(W, F) < kMinEdgeExtentRatio);
    CHECK_THROWS_WITH_AS(check_input(W, F), doctest::Contains("below TetGen's relative tolerance"), InvalidInput);
    Eigen::MatrixXd TV;
    Eigen::MatrixXi TT;
    CHECK_THROWS_WITH_AS(tetrahedralize(W, F, {}, TV, TT), doctest::Contains("not run: the shortest edge"),
                         TetGenError);
    // Scale invariant: the same shape scaled by 1e-9 is refused too (rescaling would not help).
    CHECK_THROWS_AS(check_input((W * 1e-9).eval(), F), InvalidInput);
  }
  // A whole mesh far from the origin or very large is fine (the ratio is what TetGen needs).
  CHECK_NOTHROW(check_input((V * 1e9).eval(), F));
  CHECK_NOTHROW(check_input((V.array() + 1e9).matrix().eval(), F));
}
