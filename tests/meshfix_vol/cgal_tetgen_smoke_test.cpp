// CGAL and TetGen are really linked and behave as meshfix-vol relies on:
// - CGAL's exact orient3d decides a case that floating point gets wrong;
// - CGAL's self_intersections finds the one crossing pair of a two-triangle soup;
// - TetGen tetrahedralizes a cube from its boundary without boundary Steiner points ("pY"),
//   with positive tets (.ele order, det[b-a, c-a, d-a] > 0) whose volumes sum to 1.
#include <doctest/doctest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <cmath>
#include <iterator>
#include <tetgen.h>
#include <utility>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

TEST_CASE("CGAL exact orientation decides a point a hair above a plane") {
  // d lies 2^-60 above the plane of a, b, c with coordinates near 1: far below double's rounding
  // of the naive determinant, exactly positive for the filtered exact predicate.
  const K::Point_3 a(0, 0, 1), b(1, 0, 1), c(0, 1, 1);
  const K::Point_3 d(0.1, 0.1, 1.0 + std::ldexp(1.0, -52));
  CHECK(CGAL::orientation(a, b, c, d) == CGAL::POSITIVE);
  const K::Point_3 e(0.1, 0.1, 1.0);
  CHECK(CGAL::orientation(a, b, c, e) == CGAL::COPLANAR);
}

TEST_CASE("CGAL self_intersections reports the crossing pair only") {
  std::vector<K::Point_3> pts = {{0, 0, 0},   {2, 0, 0},  {0, 2, 0},     // t0 in z = 0
                                 {0.5, 0.5, -1}, {0.5, 0.5, 1}, {1.5, 1.5, 0.3},  // t1 pierces t0
                                 {5, 5, 5},   {6, 5, 5},  {5, 6, 5}};    // t2 far away
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  Mesh mesh;
  std::vector<Mesh::Face_index> faces;
  for (int t = 0; t < 3; ++t) {
    faces.push_back(mesh.add_face(mesh.add_vertex(pts[3 * t]), mesh.add_vertex(pts[3 * t + 1]),
                                  mesh.add_vertex(pts[3 * t + 2])));
  }
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(mesh, std::back_inserter(pairs));
  REQUIRE(pairs.size() == 1);
  CHECK(std::min(pairs[0].first, pairs[0].second) == faces[0]);
  CHECK(std::max(pairs[0].first, pairs[0].second) == faces[1]);
}

TEST_CASE("TetGen tetrahedralizes a cube without boundary Steiner points") {
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = 8;
  in.pointlist = new REAL[8 * 3];
  for (int i = 0; i < 8; ++i) {
    in.pointlist[3 * i + 0] = (i & 1) ? 1.0 : 0.0;
    in.pointlist[3 * i + 1] = (i & 2) ? 1.0 : 0.0;
    in.pointlist[3 * i + 2] = (i & 4) ? 1.0 : 0.0;
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  in.numberoffacets = 6;
  in.facetlist = new tetgenio::facet[6];
  for (int f = 0; f < 6; ++f) {
    tetgenio::facet& fa = in.facetlist[f];
    tetgenio::init(&fa);
    fa.numberofpolygons = 1;
    fa.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&fa.polygonlist[0]);
    fa.polygonlist[0].numberofvertices = 4;
    fa.polygonlist[0].vertexlist = new int[4];
    for (int k = 0; k < 4; ++k) fa.polygonlist[0].vertexlist[k] = quads[f][k];
  }
  char switches[] = "pYQ";
  tetrahedralize(switches, &in, &out);
  REQUIRE(out.numberoftetrahedra >= 5);
  CHECK(out.numberofpoints == 8);  // no Steiner point anywhere, boundary included
  double total = 0;
  for (int t = 0; t < out.numberoftetrahedra; ++t) {
    const int* v = &out.tetrahedronlist[4 * t];
    auto p = [&](int k) {
      const REAL* q = &out.pointlist[3 * v[k]];
      return K::Point_3(q[0], q[1], q[2]);
    };
    // TetGen's .ele order: det[b-a, c-a, d-a] > 0, which is CGAL's orientation POSITIVE (and
    // CGAL::volume = det/6), decided exactly.
    CHECK(CGAL::orientation(p(0), p(1), p(2), p(3)) == CGAL::POSITIVE);
    const double vol = CGAL::to_double(CGAL::volume(p(0), p(1), p(2), p(3)));
    CHECK(vol > 0);
    total += vol;
  }
  CHECK(total == doctest::Approx(1.0).epsilon(1e-12));
}
