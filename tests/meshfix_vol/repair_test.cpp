// meshfix-vol --repair's steps (issue #16 part 1): a generated local fold is found, listed and
// unfolded with small moves (checked against the independent solid-angle winding count), a fold
// that needs more than the bound and a sheet pulled through stay rejected, a hole is filled, a
// jittered STL soup is welded (two solids touching at one vertex stay apart), and a valid mesh
// passes through bit for bit.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cstring>
#include <filesystem>
#include <set>

#include "meshfix_vol/check_input.h"
#include "meshfix_vol/crumpled_vertices.h"
#include "meshfix_vol/mean_edge_length.h"
#include "meshfix_vol/mesh_io.h"
#include "meshfix_vol/orient_faces.h"
#include "meshfix_vol/remove_degenerate_faces.h"
#include "meshfix_vol/repair_surface.h"
#include "meshfix_vol/self_intersections.h"
#include "meshfix_vol/shapes.h"
#include "meshfix_vol/smooth_flaps.h"
#include "meshfix_vol/split_nonmanifold_vertices.h"
#include "meshfix_vol/unfold_folds.h"
#include "meshfix_vol/weld_vertices.h"
#include "repair_cases.h"
#include "solid_angle_winding.h"
#include "test_meshes.h"

using namespace meshfix_vol;
using meshfix_vol_test::solid_angle_winding;

namespace {

bool same_bits(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return A.rows() == B.rows() && A.cols() == B.cols() && std::memcmp(A.data(), B.data(), sizeof(double) * A.size()) == 0;
}

// The report of the step called `name` (the steps' order is repair_surface's business).
const RepairStepReport& step(const RepairReport& r, const std::string& name) {
  for (const RepairStepReport& t : r.steps)
    if (t.name == name) return t;
  FAIL("no repair step " << name);
  return r.steps.front();
}

}  // namespace

TEST_CASE("a generated fold: listed by the check, unfolded by moving a few vertices a little") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  const int tip = meshfix_vol_test::poked_pancake(0.3, V, F);
  const double h = mean_edge_length(V, F);
  // The check rejects it and lists the fold: its point has winding -1 by the independent count.
  InputReport r;
  try {
    check_input(V, F);
    FAIL("the fold was not rejected");
  } catch (const NegativeWindingInput& e) {
    r = e.report;
    CHECK(std::string(e.what()).find("1 fold: fold 1: winding -1 at (") != std::string::npos);
    CHECK(std::string(e.what()).find("vertices") != std::string::npos);
  }
  REQUIRE(r.folds.size() == 1);
  const Fold& fold = r.folds[0];
  CHECK(fold.winding == -1);
  CHECK(solid_angle_winding(V, F, fold.point) == doctest::Approx(-1).epsilon(1e-6));
  CHECK(std::binary_search(fold.vertices.begin(), fold.vertices.end(), tip));
  CHECK(fold.vertices.size() < 40);

  Eigen::MatrixXd UV;
  std::vector<FoldRepair> details;
  const RepairStepReport rep = unfold_folds(V, F, UnfoldOptions{}, UV, &details);
  CHECK(rep.count == 1);
  CHECK(rep.vertices_moved > 0);
  CHECK(rep.vertices_moved <= static_cast<int>(fold.vertices.size()));
  CHECK(rep.max_displacement <= 1.0 * h);
  // The tip had to come back through the bottom sheet: at least its poke depth.
  CHECK((UV.row(tip) - V.row(tip)).norm() >= 0.3 * h * 0.9);
  // Only fold vertices moved; the others are bit-identical.
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (!std::binary_search(fold.vertices.begin(), fold.vertices.end(), static_cast<int>(i)))
      CHECK(same_bits(UV.row(i), V.row(i)));
  // Valid now, by the exact check, and by the independent count at the former fold point and
  // at the faces' centroids, both sides.
  const InputReport after = check_input(UV, F);
  CHECK(after.min_winding == 0);
  CHECK(solid_angle_winding(UV, F, fold.point) > -0.5);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = UV.row(F(f, 0)), b = UV.row(F(f, 1)), c = UV.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized(), g = (a + b + c) / 3;
    CHECK(solid_angle_winding(UV, F, g + 1e-5 * n) > -0.5);
    CHECK(solid_angle_winding(UV, F, g - 1e-5 * n) > -0.5);
  }
  // No new intersecting pair (the spike was the only intersection).
  CHECK(SelfIntersections(F).intersecting_pairs(UV).size() <= SelfIntersections(F).intersecting_pairs(V).size());
}

TEST_CASE("a fold needing more than the bound, and a sheet pulled through, are refused with their size") {
  Eigen::MatrixXd V, UV;
  Eigen::MatrixXi F;
  meshfix_vol_test::poked_pancake(3.0, V, F);
  CHECK_THROWS_WITH_AS(unfold_folds(V, F, UnfoldOptions{}, UV),
                       doctest::Contains("within --max-repair-displacement 1 mean edges"), InvalidInput);
  CHECK_THROWS_WITH_AS(unfold_folds(V, F, UnfoldOptions{}, UV), doctest::Contains("mean edges across"), InvalidInput);
  // The small fold too, with a bound below its depth.
  meshfix_vol_test::poked_pancake(0.3, V, F);
  UnfoldOptions tight;
  tight.max_displacement = 0.1;
  CHECK_THROWS_AS(unfold_folds(V, F, tight, UV), InvalidInput);
  pulled_through_sphere(2.6, 24, 24, V, F);
  CHECK_THROWS_WITH_AS(unfold_folds(V, F, UnfoldOptions{}, UV), doctest::Contains("cannot unfold fold"), InvalidInput);
}

TEST_CASE("a hole is filled; the input's vertices and faces keep their indices and bits") {
  Eigen::MatrixXd V, RV;
  Eigen::MatrixXi F, RF;
  meshfix_vol_test::holed_sphere(V, F);
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("not closed"), InvalidInput);
  const RepairReport r = repair_surface(V, F, RepairOptions{}, RV, RF);
  CHECK(r.changed);
  CHECK(step(r, "holes").count == 1);
  CHECK(step(r, "holes").faces_added >= 2);
  CHECK(same_bits(RV.topRows(V.rows()), V));
  CHECK(RF.topRows(F.rows()) == F);
  CHECK_NOTHROW(check_input(RV, RF));
  // A hole above the bound is refused with its size.
  RepairOptions small;
  small.max_hole_edges = 3;
  CHECK_THROWS_WITH_AS(repair_surface(V, F, small, RV, RF), doctest::Contains("a hole of 4 edges"), InvalidInput);
}

TEST_CASE("an STL soup is welded; two closed fans touching at one point stay apart") {
  Eigen::MatrixXd V, SV, RV;
  Eigen::MatrixXi F, SF, RF;
  pulled_through_sphere(0.0, 10, 12, V, F);
  const std::string path = (std::filesystem::temp_directory_path() / "meshfix_vol_repair_soup.stl").string();
  REQUIRE(meshfix_vol_test::write_jittered_stl(path, V, F, 1e-6));
  read_mesh(path, SV, SF);
  std::filesystem::remove(path);
  CHECK(SV.rows() > 2 * V.rows());  // every corner its own vertex (no two share their bits)
  CHECK_THROWS_AS(check_input(SV, SF), InvalidInput);
  const RepairReport r = repair_surface(SV, SF, RepairOptions{}, RV, RF);
  CHECK(RV.rows() == V.rows());
  CHECK(RF.rows() == F.rows());  // the needle dropped
  CHECK(step(r, "weld").count == SV.rows() - V.rows());
  CHECK(step(r, "weld").max_displacement <= 2e-6 * 1.8 * mean_edge_length(V, F));
  CHECK(step(r, "degenerate_faces").faces_removed == 1);
  CHECK_NOTHROW(check_input(RV, RF));

  // Two octahedra touching at a vertex, as a soup: the shared point stays two vertices.
  Eigen::MatrixXd A, B, W;
  Eigen::MatrixXi FA, FB, WF;
  meshfix_vol_test::octahedron(1.0, Eigen::RowVector3d::Zero(), A, FA);
  meshfix_vol_test::octahedron(1.0, Eigen::RowVector3d(2, 0, 0), B, FB);  // A's vertex 0 = B's vertex 1
  Eigen::MatrixXd soup(3 * 16, 3);
  Eigen::MatrixXi sf(16, 3);
  for (int t = 0; t < 16; ++t)
    for (int k = 0; k < 3; ++k) {
      soup.row(3 * t + k) = t < 8 ? A.row(FA(t, k)) : B.row(FB(t - 8, k));
      sf(t, k) = 3 * t + k;
    }
  weld_vertices(soup, sf, 1e-9, W, WF);
  CHECK(W.rows() == 12);  // 6 + 6: the touching point is not merged into one non-manifold vertex
  const InputReport two = check_input(W, WF);
  CHECK(two.components == 2);
}

TEST_CASE("a degenerate face is dropped or flipped only where the surface stays closed") {
  Eigen::MatrixXd V, RV;
  Eigen::MatrixXi F, RF;
  meshfix_vol_test::octahedron(1.0, Eigen::RowVector3d::Zero(), V, F);
  // A zero-area face: the top face (0, 2, 4) split at the middle m of edge (0, 2) into (0, m, 4)
  // and (m, 2, 4), the gap to the bottom face (2, 0, 5) closed by the collinear (0, 2, m).
  V.conservativeResize(7, 3);
  V.row(6) = 0.5 * (V.row(0) + V.row(2));
  Eigen::MatrixXi G(10, 3);
  G << 0, 6, 4, 6, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 0, 2, 6, 1, 2, 5, 3, 1, 5, 0, 3, 5, 2, 0, 5;
  // (0, 2, 6) is collinear; (2, 0, 5) is the neighbour across its longest edge.
  CHECK_THROWS_WITH_AS(check_input(V, G), doctest::Contains("zero area"), InvalidInput);
  const RepairStepReport r = remove_degenerate_faces(V, G, RV, RF);
  CHECK(r.count == 1);
  CHECK(RF.rows() == G.rows());
  CHECK_NOTHROW(check_input(RV, RF));
}

// #16: CGAL's elk has a face folded back over its neighbours (edges turned 179, 179, 165
// degrees) that makes all its intersecting pairs; the reverse flow unfolds it and Ω stalled
// folding it back (the CLI case repair_elk maps the elk itself). Here a generated flap.
TEST_CASE("a face turned over its neighbours: found, smoothed away within the bound, left alone without an intersection") {
  Eigen::MatrixXd V, UV, RV;
  Eigen::MatrixXi F, RF;
  const int tip = meshfix_vol_test::flapped_pancake(1.2, -0.05, V, F);
  const double h = mean_edge_length(V, F);
  const std::vector<int> flaps = flap_faces(V, F);
  REQUIRE(flaps.size() == 1);
  CHECK((F(flaps[0], 0) == tip || F(flaps[0], 1) == tip || F(flaps[0], 2) == tip));  // a face of the moved vertex
  // Valid input as it is: no intersecting pair, no negative winding; --repair leaves it bit for
  // bit (an intersection-free flap is meshed as it is) and says so.
  CHECK(SelfIntersections(F).intersecting_pairs(V).empty());
  CHECK(check_input(V, F).min_winding == 0);
  const RepairReport r = repair_surface(V, F, RepairOptions{}, RV, RF);
  CHECK_FALSE(r.changed);
  CHECK(same_bits(RV, V));
  REQUIRE(r.steps.back().name == "flaps");
  CHECK(r.steps.back().count == 0);
  CHECK(r.steps.back().note.find("1 group without an intersecting pair around it left as it is") != std::string::npos);
  // The smoothing itself (as for a flap next to an intersection): no flap left, the flap's three
  // vertices moved within the bound, every other vertex bit-identical, still valid.
  FlapOptions o;
  o.only_intersecting = false;
  const RepairStepReport rep = smooth_flaps(V, F, o, UV);
  CHECK(rep.count == 1);
  CHECK(rep.vertices_moved == 3);
  CHECK(rep.max_displacement <= 1.0 * h);
  CHECK(rep.max_displacement > 0.1 * h);
  CHECK(flap_faces(UV, F).empty());
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const bool of_flap = F(flaps[0], 0) == i || F(flaps[0], 1) == i || F(flaps[0], 2) == i;
    if (!of_flap) CHECK(same_bits(UV.row(i), V.row(i)));
  }
  CHECK(SelfIntersections(F).intersecting_pairs(UV).empty());
  CHECK(check_input(UV, F).min_winding == 0);
  // A bound too small to clear it: left, and named.
  o.max_displacement = 0.05;
  const RepairStepReport tight = smooth_flaps(V, F, o, UV);
  CHECK(tight.count == 0);
  CHECK(same_bits(UV, V));
  CHECK(tight.note.find("left as they are: face " + std::to_string(flaps[0])) != std::string::npos);
}

// #16: CGAL's cow and ChineseDragon-10kv have vertices whose own faces overlap (their link, the
// ring seen from the vertex on the unit sphere, crosses itself once; by Whitney's formula a closed
// curve with an odd number of double points has an even turning number, so it bounds no
// immersed disk and no locally injective map keeps the vertex as it is). Here the smallest such
// fan: four faces around the origin whose ring, seen from it, is a bowtie.
TEST_CASE("a vertex whose faces overlap each other is crumpled; a convex or a saddle vertex is not") {
  Eigen::MatrixXd V(5, 3);
  V << 0, 0, 0, 1, 1, -1, -1, -1, -1, -1, 1, -1, 1, -1, -1;
  Eigen::MatrixXi bowtie(4, 3), square(4, 3);
  bowtie << 0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1;  // ring 1, 2, 3, 4: (1,1), (-1,-1), (-1,1), (1,-1)
  square << 0, 1, 3, 0, 3, 2, 0, 2, 4, 0, 4, 1;  // ring 1, 3, 2, 4: around the square
  CHECK(crumpled_vertices(V, bowtie) == std::vector<int>{0});
  CHECK(crumpled_vertices(V, square).empty());
  // The overlap is real: the bowtie's faces 0 and 2 cross along a segment from the origin
  // (exact test, faces sharing only the apex).
  CHECK_FALSE(SelfIntersections(bowtie).intersecting_pairs(V).empty());
  CHECK(SelfIntersections(square).intersecting_pairs(V).empty());
  // A saddle (ring going up and down around the apex) is no crumpled vertex.
  Eigen::MatrixXd S(7, 3);
  Eigen::MatrixXi saddle(6, 3);
  S.row(0) << 0, 0, 0;
  for (int k = 0; k < 6; ++k)
    S.row(k + 1) << std::cos(k * M_PI / 3), std::sin(k * M_PI / 3), (k % 2 ? 0.8 : -0.8);
  for (int k = 0; k < 6; ++k) saddle.row(k) << 0, k + 1, (k + 1) % 6 + 1;
  CHECK(crumpled_vertices(S, saddle).empty());
  // Only the listed vertices are tested (their faces given).
  const std::vector<std::vector<int>> faces_of = {{0, 1, 2, 3}, {0, 3}, {0, 1}, {1, 2}, {2, 3}};
  CHECK(crumpled_vertices(V, bowtie, faces_of, {}).empty());
  CHECK(crumpled_vertices(V, bowtie, faces_of, {1, 2, 3, 4}).empty());
  CHECK(crumpled_vertices(V, bowtie, faces_of, {0}) == std::vector<int>{0});
}

// The flap step smooths a crumpled vertex too: on a sphere, two ring neighbours of a vertex
// next to each other around it swap places (its ring, seen from it, then crosses itself, and
// its faces cross: intersecting pairs); smoothed, no vertex is crumpled and no pair is left.
TEST_CASE("a crumpled vertex next to intersecting pairs is smoothed away within the bound") {
  Eigen::MatrixXd V, UV;
  Eigen::MatrixXi F;
  const int v = meshfix_vol_test::crumpled_sphere(0.6, V, F);  // just past each other
  REQUIRE(v >= 0);
  const std::vector<int> crumpled = crumpled_vertices(V, F);
  REQUIRE(std::find(crumpled.begin(), crumpled.end(), v) != crumpled.end());
  REQUIRE_FALSE(SelfIntersections(F).intersecting_pairs(V).empty());
  const double h = mean_edge_length(V, F);
  FlapOptions o;
  const RepairStepReport rep = smooth_flaps(V, F, o, UV);
  MESSAGE(rep.note);
  CHECK(rep.count >= 1);
  CHECK(rep.max_displacement <= 1.0 * h);
  CHECK(crumpled_vertices(UV, F).empty());
  CHECK(SelfIntersections(F).intersecting_pairs(UV).empty());
  CHECK(check_input(UV, F).min_winding == 0);
}

TEST_CASE("a mesh that needs no repair is left bit for bit") {
  Eigen::MatrixXd V, RV;
  Eigen::MatrixXi F, RF;
  coiled_capsule(1.0, 0.3, 1.25, 0.35, 60, 8, V, F);  // self-intersecting, valid
  const RepairReport r = repair_surface(V, F, RepairOptions{}, RV, RF);
  CHECK_FALSE(r.changed);
  CHECK(same_bits(RV, V));
  CHECK(RF == F);
  for (const RepairStepReport& s : r.steps) {
    CHECK(s.vertices_moved == 0);
    CHECK(s.faces_added + s.faces_removed == 0);
  }
}

// #16 follow-up: an inside-out component (winding -1 everywhere inside) was moved by the fold
// step as one big fold (CGAL's beam, open_cube), and the validator then rejected the map.
TEST_CASE("an inside-out component is reoriented before the fold step; a cavity is left alone") {
  Eigen::MatrixXd V, RV;
  Eigen::MatrixXi F, RF;
  pulled_through_sphere(0.0, 10, 12, V, F);
  Eigen::MatrixXi G = F;
  G.col(1).swap(G.col(2));
  CHECK(solid_angle_winding(V, G, Eigen::Vector3d(0, 0, 0)) < -0.5);  // independent: inside-out
  CHECK_THROWS_WITH_AS(check_input(V, G), doctest::Contains("it is inside-out; flip its faces"), NegativeWindingInput);
  CHECK_THROWS_WITH_AS(check_input(V, G), doctest::Contains("--repair reorients"), NegativeWindingInput);
  const RepairReport r = repair_surface(V, G, RepairOptions{}, RV, RF);
  REQUIRE(r.steps.size() == 9);  // weld, degenerate_faces, face_orientation, split_vertices, holes,
                                 // split_vertices_after_holes, orientation, folds, flaps
  CHECK(r.steps[6].name == "orientation");
  CHECK(r.steps[7].name == "folds");
  CHECK(step(r, "face_orientation").faces_flipped == 0);  // consistent, only the wrong side out
  CHECK(step(r, "orientation").count == 1);
  CHECK(step(r, "orientation").faces_flipped == F.rows());
  CHECK(step(r, "orientation").vertices_moved == 0);
  CHECK(step(r, "folds").count == 0);  // the fold step does not see it
  CHECK(r.folds.empty());
  CHECK(r.changed);
  CHECK(same_bits(RV, V));
  CHECK(RF == F);  // exactly the outward sphere
  CHECK(solid_angle_winding(RV, RF, Eigen::Vector3d(0, 0, 0)) > 0.5);
  CHECK_NOTHROW(check_input(RV, RF));

  // A small inward sphere inside an outward one is a cavity (winding 0 inside it, 1 in the shell):
  // valid as it is, nothing flipped. An inside-out sphere beside it (not nested) is flipped alone.
  Eigen::MatrixXd S(2 * V.rows(), 3);
  Eigen::MatrixXi T(2 * F.rows(), 3);
  S << 3.0 * V, V;
  T << F, G.array() + static_cast<int>(V.rows());
  CHECK(solid_angle_winding(S, T, Eigen::Vector3d(0, 0, 0)) == doctest::Approx(0).epsilon(0.01));
  CHECK_NOTHROW(check_input(S, T));
  const RepairReport cavity = repair_surface(S, T, RepairOptions{}, RV, RF);
  CHECK(step(cavity, "orientation").count == 0);
  CHECK_FALSE(cavity.changed);
  CHECK(RF == T);
  S.bottomRows(V.rows()).col(0).array() += 10.0;  // now beside it
  const RepairReport beside = repair_surface(S, T, RepairOptions{}, RV, RF);
  CHECK(step(beside, "orientation").count == 1);
  CHECK(step(beside, "orientation").faces_flipped == F.rows());
  CHECK(RF.topRows(F.rows()) == F);
  CHECK(RF.bottomRows(F.rows()) == Eigen::MatrixXi(F.array() + static_cast<int>(V.rows())));
  CHECK_NOTHROW(check_input(RV, RF));
}

// #16 corpus: CGAL's *-shuffled.off (cube, tet, cube4, oblong, blobby) flip faces at random; the
// hole step refused them as non-manifold, because CGAL cannot build a mesh from them.
TEST_CASE("faces flipped against their neighbours are flipped back, the fewer of the two ways") {
  Eigen::MatrixXd V, RV;
  Eigen::MatrixXi F, RF;
  pulled_through_sphere(0.0, 10, 12, V, F);
  Eigen::MatrixXi G = F;
  int flipped = 0;
  for (Eigen::Index f = 0; f < F.rows(); f += 7, ++flipped) std::swap(G(f, 1), G(f, 2));
  CHECK_THROWS_WITH_AS(check_input(V, G), doctest::Contains("not consistently oriented"), InvalidInput);
  CHECK_THROWS_WITH_AS(check_input(V, G), doctest::Contains("--repair flips"), InvalidInput);
  const RepairReport r = repair_surface(V, G, RepairOptions{}, RV, RF);
  REQUIRE(r.steps.size() == 9);
  CHECK(r.steps[2].name == "face_orientation");  // before the hole step, which needs it
  CHECK(r.steps[4].name == "holes");
  CHECK(step(r, "face_orientation").count == 1);
  CHECK(step(r, "face_orientation").faces_flipped == flipped);
  CHECK(step(r, "orientation").count == 0);  // the majority was outward already
  CHECK(r.changed);
  CHECK(same_bits(RV, V));
  CHECK(RF == F);  // the sphere as generated
  CHECK(solid_angle_winding(RV, RF, Eigen::Vector3d(0, 0, 0)) > 0.5);
  CHECK_NOTHROW(check_input(RV, RF));

  // All but three faces flipped: the three are flipped (the fewer), and the orientation step then
  // turns the inside-out sphere outward: again the sphere as generated.
  Eigen::MatrixXi H = F;
  H.col(1).swap(H.col(2));
  for (int f : {0, 40, 90}) std::swap(H(f, 1), H(f, 2));
  const RepairReport most = repair_surface(V, H, RepairOptions{}, RV, RF);
  CHECK(step(most, "face_orientation").faces_flipped == 3);
  CHECK(step(most, "orientation").faces_flipped == F.rows());
  CHECK(RF == F);

  // Nothing to flip: the faces are handed on as they are.
  Eigen::MatrixXi same;
  CHECK(orient_faces(F, same).faces_flipped == 0);
  CHECK(same == F);
}

TEST_CASE("a one-sided surface (a Moebius band) cannot be oriented and is refused with an edge") {
  // n quads around a loop, the last one joined to the first with its two sides swapped.
  const int n = 9;
  Eigen::MatrixXi F(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    const int a0 = 2 * i, a1 = 2 * i + 1;
    const bool twist = i == n - 1;
    const int b0 = twist ? 1 : 2 * (i + 1), b1 = twist ? 0 : 2 * (i + 1) + 1;
    F.row(2 * i) << a0, b0, b1;
    F.row(2 * i + 1) << a0, b1, a1;
  }
  Eigen::MatrixXi RF;
  CHECK_THROWS_WITH_AS(orient_faces(F, RF), doctest::Contains("one-sided"), InvalidInput);
  // Without the twist the same band (a cylinder) is oriented as written.
  F.row(2 * n - 2) << 2 * n - 2, 0, 1;
  F.row(2 * n - 1) << 2 * n - 2, 1, 2 * n - 1;
  CHECK(orient_faces(F, RF).faces_flipped == 0);
  CHECK(RF == F);
}

// #16 corpus: CGAL's pig.stl has 410 holes, most of them single missing triangles; at 14 vertices
// every other triangle around the vertex is missing, and the border loop passes the vertex two or
// three times, which CGAL's hole filling cannot triangulate.
TEST_CASE("every other triangle missing around a vertex: the loop through it is cut there and closed") {
  Eigen::MatrixXd V, RV;
  Eigen::MatrixXi F, RF;
  pulled_through_sphere(0.0, 10, 12, V, F);
  // A vertex of valence 6 away from the poles, and its faces in order around it.
  int hub = -1;
  std::vector<int> around;
  for (Eigen::Index v = 0; v < V.rows() && hub < 0; ++v) {
    if (std::abs(V(v, 2)) > 0.5) continue;
    around.clear();
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      if ((F.row(f).array() == static_cast<int>(v)).any()) around.push_back(static_cast<int>(f));
    if (around.size() == 6) hub = static_cast<int>(v);
  }
  REQUIRE(hub >= 0);
  // Order the six by walking across shared edges.
  std::vector<int> ring{around[0]};
  while (ring.size() < around.size())
    for (int f : around) {
      if (std::find(ring.begin(), ring.end(), f) != ring.end()) continue;
      int shared = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) shared += F(ring.back(), i) == F(f, j);
      if (shared == 2) {
        ring.push_back(f);
        break;
      }
    }
  // The three faces left around it come first in the file, as in the pig: the mesh is built face by
  // face, each of them starts its own fan at the vertex, and the border through it then runs from
  // one gap into the next (one loop of 9 edges through the vertex three times, not three loops).
  const std::set<int> removed{ring[0], ring[2], ring[4]};
  Eigen::MatrixXi G(F.rows() - 3, 3);
  G.topRows(3) << F.row(ring[1]), F.row(ring[3]), F.row(ring[5]);
  for (Eigen::Index f = 0, n = 3; f < F.rows(); ++f)
    if (!removed.count(static_cast<int>(f)) && f != ring[1] && f != ring[3] && f != ring[5]) G.row(n++) = F.row(f);
  CHECK_THROWS_WITH_AS(check_input(V, G), doctest::Contains("not closed"), InvalidInput);
  const RepairReport r = repair_surface(V, G, RepairOptions{}, RV, RF);
  const RepairStepReport& holes = step(r, "holes");
  INFO(holes.note);
  CHECK(holes.note.find("passes a vertex more than once: cut there into 3 loops") != std::string::npos);
  CHECK(holes.faces_added == 3);     // the three triangles themselves
  CHECK(holes.vertices_added == 0);
  CHECK(same_bits(RV, V));
  CHECK(RF.topRows(G.rows()) == G);
  CHECK_NOTHROW(check_input(RV, RF));  // closed, manifold, oriented, no intersection
  // The three new faces are the removed ones (same vertices, same winding up to rotation).
  for (Eigen::Index f = G.rows(); f < RF.rows(); ++f) {
    bool found = false;
    for (int g : removed)
      for (int k = 0; k < 3; ++k)
        found = found || (RF(f, 0) == F(g, k) && RF(f, 1) == F(g, (k + 1) % 3) && RF(f, 2) == F(g, (k + 2) % 3));
    CHECK(found);
  }

  // The same, and also the face across ring[0]'s outer edge: that hole has 4 edges, and is closed
  // by a fan from a new vertex.
  int across = -1;
  for (Eigen::Index f = 0; f < F.rows() && across < 0; ++f) {
    if (f == ring[0] || (F.row(f).array() == hub).any()) continue;
    int shared = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) shared += F(ring[0], i) == F(f, j);
    if (shared == 2) across = static_cast<int>(f);
  }
  REQUIRE(across >= 0);
  Eigen::MatrixXi H(G.rows() - 1, 3);
  for (Eigen::Index f = 0, n = 0; f < G.rows(); ++f)
    if (G.row(f) != F.row(across)) H.row(n++) = G.row(f);
  const RepairReport two = repair_surface(V, H, RepairOptions{}, RV, RF);
  const RepairStepReport& h2 = step(two, "holes");
  INFO(h2.note);
  CHECK(h2.note.find("cut there into 3 loops") != std::string::npos);
  CHECK(h2.faces_added == 4 + 1 + 1);
  CHECK(h2.vertices_added == 1);
  REQUIRE(RV.rows() == V.rows() + 1);
  CHECK(same_bits(RV.topRows(V.rows()), V));
  CHECK(RF.topRows(H.rows()) == H);
  // The new vertex is the centroid of the 4-edge loop: near the vertex, just inside the sphere.
  CHECK((RV.row(V.rows()) - V.row(hub)).norm() < 2 * mean_edge_length(V, F));
  CHECK(RV.row(V.rows()).norm() < 1.0);
  CHECK_NOTHROW(check_input(RV, RF));
}

TEST_CASE("a stray face, sharing no edge, is dropped; the surface it touches is left as it was") {
  Eigen::MatrixXd V, RV;
  Eigen::MatrixXi F, RF;
  pulled_through_sphere(0.0, 10, 12, V, F);
  // A lone triangle touching the sphere at one vertex, sticking out of it.
  const int at = F(5, 0);
  Eigen::MatrixXd S(V.rows() + 2, 3);
  S << V, 1.5 * V.row(at) + Eigen::RowVector3d(0.1, 0, 0), 1.5 * V.row(at) + Eigen::RowVector3d(0, 0.1, 0);
  Eigen::MatrixXi T(F.rows() + 1, 3);
  T << F, Eigen::RowVector3i(at, static_cast<int>(V.rows()), static_cast<int>(V.rows()) + 1);
  CHECK_THROWS_AS(check_input(S, T), InvalidInput);
  const RepairReport r = repair_surface(S, T, RepairOptions{}, RV, RF);
  const RepairStepReport& d = step(r, "degenerate_faces");
  CHECK(d.faces_removed == 1);
  CHECK(d.vertices_removed == 2);
  CHECK(d.note.find("1 of them stray") != std::string::npos);
  CHECK(step(r, "holes").count == 0);
  CHECK(same_bits(RV, V));
  CHECK(RF == F);
}

// #16 corpus: CGAL's oblong-shuffled has two vertices twice (at identical positions) along a slit
// of 6 edges, and faces with random windings. The weld refused to join faces that ran the slit the
// same way, the hole step filled the slit (folded flat: 76 intersecting pairs) and Ω stalled.
TEST_CASE("a slit between vertices at identical positions is welded across windings, then oriented") {
  Eigen::MatrixXd V, RV;
  Eigen::MatrixXi F, RF;
  pulled_through_sphere(0.0, 10, 12, V, F);
  // The faces south of the latitude ring nearest the equator take copies of its vertices (a slit
  // all around) and the other winding.
  double ring_z = 1;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (std::abs(V(i, 2)) < std::abs(ring_z)) ring_z = V(i, 2);
  std::vector<int> copy_of(static_cast<size_t>(V.rows()), -1);
  std::vector<Eigen::RowVector3d> extra;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (std::abs(V(i, 2) - ring_z) < 1e-12) {
      copy_of[static_cast<size_t>(i)] = static_cast<int>(V.rows() + static_cast<Eigen::Index>(extra.size()));
      extra.push_back(V.row(i));
    }
  REQUIRE(extra.size() >= 3);
  Eigen::MatrixXd S(V.rows() + static_cast<Eigen::Index>(extra.size()), 3);
  S.topRows(V.rows()) = V;
  for (size_t k = 0; k < extra.size(); ++k) S.row(V.rows() + static_cast<Eigen::Index>(k)) = extra[k];
  Eigen::MatrixXi T = F;
  int south = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (V.row(F(f, 0)).z() + V.row(F(f, 1)).z() + V.row(F(f, 2)).z() >= 3 * ring_z) continue;
    ++south;
    for (int k = 0; k < 3; ++k)
      if (copy_of[static_cast<size_t>(F(f, k))] >= 0) T(f, k) = copy_of[static_cast<size_t>(F(f, k))];
    std::swap(T(f, 1), T(f, 2));
  }
  REQUIRE(south > 0);
  CHECK_THROWS_WITH_AS(check_input(S, T), doctest::Contains("not closed"), InvalidInput);
  const RepairReport r = repair_surface(S, T, RepairOptions{}, RV, RF);
  CHECK(step(r, "weld").count == static_cast<int>(extra.size()));
  CHECK(step(r, "weld").max_displacement == 0);  // identical positions
  CHECK(step(r, "face_orientation").faces_flipped > 0);
  CHECK(step(r, "holes").count == 0);  // nothing left open
  CHECK(same_bits(RV, V));
  CHECK(RF == F);  // the sphere as generated
  CHECK_NOTHROW(check_input(RV, RF));
}

// #16 corpus: assimp's Wuson (OBJ, STL) has 5 vertices where separate fans of faces touch; CGAL
// cannot build such a vertex, so the hole step refused the model.
TEST_CASE("a vertex where two solids touch is split, one vertex per fan, nothing moved") {
  // Two octahedra sharing one vertex index: A's vertex 0 at (1, 0, 0) is B's vertex 1.
  Eigen::MatrixXd A, B, RV;
  Eigen::MatrixXi FA, FB, RF;
  meshfix_vol_test::octahedron(1.0, Eigen::RowVector3d::Zero(), A, FA);
  meshfix_vol_test::octahedron(1.0, Eigen::RowVector3d(2, 0, 0), B, FB);
  Eigen::MatrixXd V(11, 3);
  V << A, B.row(0), B.bottomRows(4);
  auto b_index = [](int i) { return i == 1 ? 0 : i == 0 ? 6 : i + 5; };  // B's vertex -> V's row
  Eigen::MatrixXi F(16, 3);
  F.topRows(8) = FA;
  for (int f = 0; f < 8; ++f)
    for (int k = 0; k < 3; ++k) F(8 + f, k) = b_index(FB(f, k));
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("not vertex-manifold"), InvalidInput);
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("--repair splits it"), InvalidInput);
  const RepairReport r = repair_surface(V, F, RepairOptions{}, RV, RF);
  const RepairStepReport& s = step(r, "split_vertices");
  CHECK(s.count == 1);
  CHECK(s.vertices_added == 1);
  CHECK(s.vertices_moved == 0);
  REQUIRE(RV.rows() == 12);
  CHECK(same_bits(RV.topRows(11), V));
  CHECK(RV.row(11) == V.row(0));  // the copy, at the same position
  CHECK(RF.topRows(8) == FA);     // the first fan keeps the vertex
  for (int f = 8; f < 16; ++f)
    for (int k = 0; k < 3; ++k) CHECK(RF(f, k) == (F(f, k) == 0 ? 11 : F(f, k)));
  CHECK(check_input(RV, RF).components == 2);

  // A closed octahedron touching an open one (a face missing) at that vertex: the closed fan gets
  // its own vertex before the hole filling, which then closes the other.
  Eigen::MatrixXi G(15, 3);
  G << F.topRows(8), F.block(9, 0, 7, 3);
  Eigen::MatrixXd SV;
  Eigen::MatrixXi SF;
  const RepairStepReport pre = split_nonmanifold_vertices(V, G, /*closed_fans_only=*/true, SV, SF);
  CHECK(pre.count == 1);
  CHECK(pre.vertices_added == 1);
  const RepairReport open = repair_surface(V, G, RepairOptions{}, RV, RF);
  CHECK(step(open, "split_vertices").count == 1);
  CHECK(step(open, "holes").count == 1);
  CHECK(step(open, "split_vertices_after_holes").count == 0);
  CHECK(check_input(RV, RF).components == 2);

  // Nothing to split: handed on as it is.
  CHECK(split_nonmanifold_vertices(A, FA, false, SV, SF).count == 0);
  CHECK(same_bits(SV, A));
  CHECK(SF == FA);
}
