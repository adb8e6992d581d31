// Mesh files: every format round-trips a mesh (binary STL to float precision), readers accept
// the variants real files use and reject malformed files with a message naming the file.
#include <doctest/doctest.h>

#include <unistd.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "meshfix_vol/check_input.h"
#include "meshfix_vol/mesh_io.h"
#include "meshfix_vol/self_intersections.h"
#include "meshfix_vol/shapes.h"
#include "meshfix_vol/triangulate_polygon.h"
#include "meshfix_vol_map/read_surface_mesh.h"

using namespace meshfix_vol;

namespace {
std::string tmp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "meshfix_vol_io_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}
void write_file(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
}  // namespace

TEST_CASE("every format round-trips vertices (in order) and faces") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  coiled_capsule(1.0, 0.3, 1.2, 0.35, 20, 6, V, F);
  V(0, 0) = 0.1 + 1e-15;  // needs all 17 digits
  // Named members, not a structured binding: clang's C++17 refuses INFO() of a binding (its lambda).
  for (const auto& format : {std::pair{"m.obj", false}, {"m.off", false}, {"m.ply", false},
                             {"mb.ply", true}, {"m.stl", false}, {"mb.stl", true}}) {
    const char* const name = format.first;
    const bool binary = format.second;
    INFO("format file " << name);
    const std::string p = tmp(name);
    write_mesh(p, V, F, binary);
    Eigen::MatrixXd V2;
    Eigen::MatrixXi F2;
    read_mesh(p, V2, F2);
    REQUIRE(V2.rows() == V.rows());
    REQUIRE(F2.rows() == F.rows());
    if (std::string(name).find("stl") == std::string::npos) {
      CHECK(V2 == V);
      CHECK(F2 == F);
    } else {
      // STL has no connectivity: vertices are rebuilt from coordinates in first-seen order, so
      // compare corner by corner (binary STL stores floats).
      const double tol = std::string(name) == "mb.stl" ? 1e-6 : 0.0;
      double worst = 0;
      for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int k = 0; k < 3; ++k) worst = std::max(worst, (V2.row(F2(f, k)) - V.row(F(f, k))).norm());
      CHECK(worst <= tol);
    }
  }
}

TEST_CASE("readers accept real-world variants") {
  const std::string obj = tmp("q.obj");
  write_file(obj, "# quad with texture refs\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1 -1/1\n");
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  read_mesh(obj, V, F);
  CHECK(V.rows() == 4);
  REQUIRE(F.rows() == 2);  // fan-triangulated quad
  CHECK(F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(F.row(1) == Eigen::RowVector3i(0, 2, 3));

  const std::string off = tmp("c.off");
  write_file(off, "OFF\n# comment\n3 1 0\n0 0 0\n1 0 0 # trailing\n0 1 0\n3 0 1 2 255 0 0\n");
  read_mesh(off, V, F);
  CHECK(V.rows() == 3);
  CHECK(F.rows() == 1);

  // Big-endian binary PLY with an extra vertex property and float coordinates.
  std::string ply = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto be32 = [&](uint32_t u) {
    for (int k = 3; k >= 0; --k) ply.push_back(static_cast<char>((u >> (8 * k)) & 0xff));
  };
  auto bef = [&](float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    be32(u);
  };
  const float pts[3][3] = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0.5f}};
  for (const auto& p : pts) {
    for (float c : p) bef(c);
    ply.push_back(7);
  }
  ply.push_back(3);
  be32(0), be32(1), be32(2);
  const std::string plyp = tmp("be.ply");
  write_file(plyp, ply);
  read_mesh(plyp, V, F);
  REQUIRE(V.rows() == 3);
  CHECK(V(2, 1) == 3.0);
  CHECK(V(2, 2) == 0.5);
  CHECK(F.row(0) == Eigen::RowVector3i(0, 1, 2));
}

TEST_CASE("malformed files are rejected with the file's name") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  const std::string bad = tmp("bad.off");
  write_file(bad, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  CHECK_THROWS_WITH_AS(read_mesh(bad, V, F), doctest::Contains("bad.off"), MeshIoError);
  CHECK_THROWS_WITH_AS(read_mesh(tmp("missing.obj"), V, F), doctest::Contains("cannot open"), MeshIoError);
  write_file(tmp("x.xyz"), "1 2 3\n");
  CHECK_THROWS_WITH_AS(read_mesh(tmp("x.xyz"), V, F), doctest::Contains("unknown mesh format"), MeshIoError);
  write_file(tmp("t.obj"), "v 0 0 0\nv 1 0 nan_or_garbage\n");
  CHECK_THROWS_AS(read_mesh(tmp("t.obj"), V, F), MeshIoError);
  write_file(tmp("trunc.ply"), "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\n"
                               "property double y\nproperty double z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n\x01\x02");
  // The declared size is checked against the file before reading (it used to fail inside).
  CHECK_THROWS_WITH_AS(read_mesh(tmp("trunc.ply"), V, F), doctest::Contains("declares data of at least 72 bytes"),
                       MeshIoError);
}

// Issue #17: counts a header declares are checked against the element limit and the file size
// before anything is allocated (1e12 or 4e18 PLY elements threw bad_alloc / length_error, and
// 3 * count overflowed; an element with a huge count and no properties looped forever).
TEST_CASE("declared counts are checked against the element limit and the file size") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  const std::string tri_ply_tail =
      "property float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  for (const char* count : {"1000000000000", "4000000000000000000", "9223372036854775807"}) {
    INFO(count);
    write_file(tmp("huge.ply"), std::string("ply\nformat ascii 1.0\nelement vertex ") + count + "\n" + tri_ply_tail);
    CHECK_THROWS_WITH_AS(read_mesh(tmp("huge.ply"), V, F), doctest::Contains("more than the limit of 50000000"),
                         MeshIoError);
    write_file(tmp("huge_bin.ply"), std::string("ply\nformat binary_little_endian 1.0\nelement vertex ") + count +
                                        "\n" + tri_ply_tail);
    CHECK_THROWS_WITH_AS(read_mesh(tmp("huge_bin.ply"), V, F), doctest::Contains("(--max-elements)"), MeshIoError);
    write_file(tmp("huge.off"), std::string("OFF\n") + count + " 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    CHECK_THROWS_WITH_AS(read_mesh(tmp("huge.off"), V, F), doctest::Contains("more than the limit"), MeshIoError);
  }
  // Beyond INT64_MAX, negative or not an integer: refused as a count.
  for (const char* count : {"99999999999999999999", "-1", "1e12", "3.5"}) {
    INFO(count);
    write_file(tmp("bad.ply"), std::string("ply\nformat ascii 1.0\nelement vertex ") + count + "\n" + tri_ply_tail);
    CHECK_THROWS_WITH_AS(read_mesh(tmp("bad.ply"), V, F), doctest::Contains("bad PLY element count"), MeshIoError);
    write_file(tmp("bad.off"), std::string("OFF\n3 ") + count + " 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    CHECK_THROWS_WITH_AS(read_mesh(tmp("bad.off"), V, F), doctest::Contains("bad counts"), MeshIoError);
  }
  // Within the limit but more than the file holds: refused before reading.
  write_file(tmp("short.ply"), "ply\nformat ascii 1.0\nelement vertex 40000000\n" + tri_ply_tail);
  CHECK_THROWS_WITH_AS(read_mesh(tmp("short.ply"), V, F), doctest::Contains("the PLY header declares data"),
                       MeshIoError);
  write_file(tmp("short.off"), "OFF\n40000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  CHECK_THROWS_WITH_AS(read_mesh(tmp("short.off"), V, F), doctest::Contains("bytes; the file has"), MeshIoError);
  // An element without properties holds no data: skipped whatever its count (within the limit),
  // refused above the limit (it used to loop 10^18 times).
  write_file(tmp("empty_elem.ply"), "ply\nformat ascii 1.0\nelement junk 49000000\nelement vertex 3\n" + tri_ply_tail);
  read_mesh(tmp("empty_elem.ply"), V, F);
  CHECK(V.rows() == 3);
  CHECK(F.rows() == 1);
  write_file(tmp("empty_elem2.ply"),
             "ply\nformat ascii 1.0\nelement junk 1000000000000000000\nelement vertex 3\n" + tri_ply_tail);
  CHECK_THROWS_WITH_AS(read_mesh(tmp("empty_elem2.ply"), V, F), doctest::Contains("'junk' elements declared"),
                       MeshIoError);
  // List lengths and indices stored as floating point must be whole and in range.
  write_file(tmp("float_index.ply"),
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list float float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
             "3 0 1 1e300\n");
  CHECK_THROWS_WITH_AS(read_mesh(tmp("float_index.ply"), V, F), doctest::Contains("bad PLY vertex index"),
                       MeshIoError);
  // The limit is a parameter (meshfix-vol --max-elements): vertices, triangles, binary STL count.
  Eigen::MatrixXd V1;
  Eigen::MatrixXi F1;
  coiled_capsule(1.0, 0.3, 1.2, 0.35, 8, 4, V1, F1);
  for (const auto& format : {std::pair{"lim.obj", false}, {"lim.off", false}, {"lim.ply", false},
                             {"limb.ply", true}, {"lim.stl", false}, {"limb.stl", true}}) {
    const char* const name = format.first;
    const bool binary = format.second;
    INFO(name);
    write_mesh(tmp(name), V1, F1, binary);
    CHECK_NOTHROW(read_mesh(tmp(name), V, F, F1.rows()));
    CHECK_THROWS_WITH_AS(read_mesh(tmp(name), V, F, F1.rows() - 1), doctest::Contains("more than the limit"),
                         MeshIoError);
  }
}

// Issue #17: mesh files go through rt_resample/atomic_output.h (its own suite: tests/cli); a
// failed write is a MeshIoError and leaves neither a partial target nor a temporary file.
TEST_CASE("write_mesh: a failed write is a MeshIoError and leaves nothing") {
  const auto dir = std::filesystem::temp_directory_path() / ("meshfix_vol_atomic_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  coiled_capsule(1.0, 0.3, 1.2, 0.35, 8, 4, V, F);
  CHECK_THROWS_WITH_AS(write_mesh((dir / "missing" / "c.ply").string(), V, F, true),
                       doctest::Contains("missing/c.ply: cannot open for writing"), MeshIoError);
  write_mesh((dir / "c.off").string(), V, F, false);
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  CHECK(names == std::vector<std::string>{"c.off"});  // no temporary file beside it
  std::filesystem::remove_all(dir);
}

// Found by fuzz_stl / fuzz_tetgen (#17, docs/fuzzing.md): the readers once welded a NaN STL corner
// onto another vertex (a NaN key compared equal to every key of the weld map), so the input check
// never saw it; read_mesh_data is the in-memory reader behind read_mesh.
TEST_CASE("STL: a NaN corner stays a vertex of its own; tokens with a NUL inside are not numbers") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  const std::string ascii = "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
                            "   vertex 0 1 0\n  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n"
                            "   vertex 0 0 0\n   vertex 1 0 0\n   vertex nan 1 0\n  endloop\n endfacet\nendsolid\n";
  read_mesh_data("t.stl", ascii, V, F);
  REQUIRE(V.rows() == 4);  // (0,0,0), (1,0,0), (0,1,0), (nan,1,0)
  CHECK(std::isnan(V(3, 0)));
  CHECK(F(1, 2) == 3);
  // Whole tokens only: "1\0garbage" once read as 1 (strtod stops at the NUL).
  static const char obj_text[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\0x\n";
  const std::string obj(obj_text, sizeof obj_text - 1);
  CHECK_THROWS_WITH_AS(read_mesh_data("t.obj", obj, V, F), doctest::Contains("bad face index"), MeshIoError);
  static const char off_text[] = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\0x\n3 0 1 2\n";
  const std::string off(off_text, sizeof off_text - 1);
  CHECK_THROWS_WITH_AS(read_mesh_data("t.off", off, V, F), doctest::Contains("bad vertex 2"), MeshIoError);
}

// The validator (--check, meshfix-check) has its own OFF reader (it must not share meshfix-vol's
// mistakes) but must read the same mesh from every OFF meshfix-vol reads: CGAL's cactus and dino
// are COFF with RGBA vertex colours, quint_tris has face colours. Each variant is read by both and
// compared with the plain tetrahedron; the refused ones are refused by both.
TEST_CASE("the validator's OFF reader reads what meshfix-vol's reads, colours included") {
  const std::string tet = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const std::string faces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  Eigen::MatrixXd V0, V, W;
  Eigen::MatrixXi F0, F, G;
  read_mesh_data("plain.off", "OFF\n4 4 6\n" + tet + faces, V0, F0);
  const std::vector<std::pair<const char*, std::string>> same = {
      {"COFF, RGBA vertex colours", "COFF\n4 4 0\n0 0 0 192 192 192 255 \n1 0 0 1 2 3 4\n0 1 0 9 9 9 9\n"
                                    "0 0 1 0 0 0 0\n" + faces},
      {"face colours", "OFF\n4 4 6\n" + tet + "3 0 2 1 .7 0 0 \n3 0 1 3 255 0 0\n3 0 3 2 1 1 1 1\n3 1 2 3\n"},
      {"NOFF normals", "NOFF\n4 4 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n0 0 1 0 0 1\n" + faces},
      {"STCNOFF", "STCNOFF\n4 4 0\n0 0 0 0 0 1 .5 .5 .5 1 0 0\n1 0 0 0 0 1 .5 .5 .5 1 0 0\n"
                  "0 1 0 0 0 1 .5 .5 .5 1 0 0\n0 0 1 0 0 1 .5 .5 .5 1 0 0\n" + faces},
      {"comments, counts line with extra, a face over two lines",
       "# c\nOFF 4 4 0 extra\n# v\n" + tet + "\n3 0 2\n 1\n3 0 1 3 # x\n3 0 3 2\n3 1 2 3\n"},
  };
  for (const auto& variant : same) {
    const auto& what = variant.first;
    const auto& text = variant.second;
    CAPTURE(what);
    read_mesh_data("m.off", text, V, F);
    CHECK(V == V0);
    CHECK(F == F0);
    std::string error;
    REQUIRE_MESSAGE(meshfix_vol_map::read_surface_mesh_text("m.off", text, W, G, error), error);
    CHECK(W == V0);
    CHECK(G == F0);
  }
  // A vertex split over two lines (meshfix-vol reads a vertex per line), the 4OFF/nOFF dimensions.
  const std::vector<std::string> refused = {"OFF\n4 4 0\n0 0\n0\n1 0 0\n0 1 0\n0 0 1\n" + faces,
                                            "4OFF\n4 4 0\n" + tet + faces, "nOFF\n3\n4 4 0\n" + tet + faces};
  for (const auto& text : refused) {
    CAPTURE(text);
    CHECK_THROWS_AS(read_mesh_data("m.off", text, V, F), MeshIoError);
    std::string error;
    CHECK_FALSE(meshfix_vol_map::read_surface_mesh_text("m.off", text, W, G, error));
    CHECK(error.find("m.off") != std::string::npos);
  }
}

TEST_CASE("polygons: convex faces fanned as before, concave faces ear-clipped, both readers alike") {
  // CGAL's corner_poly: an L-shaped prism whose top and bottom are concave hexagons (the
  // concave corner at vertex 6 / 7). A fan from the first corner would put triangle (8, 6, 10) in
  // the notch, outside the face.
  const std::string text =
      "OFF\n12 8 0\n0 2 1\n2 2 1\n2 0 1\n0 2 -1\n2 2 -1\n2 0 -1\n1 1 1\n1 1 -1\n0 1 1\n0 1 -1\n1 0 1\n1 0 -1\n"
      "4 3 0 1 4\n6 8 6 10 2 1 0\n4 9 8 0 3\n6 9 3 4 5 11 7\n4 5 4 1 2\n4 9 7 6 8\n4 11 5 2 10\n4 11 10 6 7\n";
  Eigen::MatrixXd V, W;
  Eigen::MatrixXi F, G;
  read_mesh_data("corner_poly.off", text, V, F);
  REQUIRE(F.rows() == 6 * 2 + 2 * 4);  // six quads, two hexagons
  std::string error;
  REQUIRE_MESSAGE(meshfix_vol_map::read_surface_mesh_text("corner_poly.off", text, W, G, error), error);
  CHECK(W == V);
  CHECK(G == F);  // the validator's reader: the same triangles
  // The quads are convex: fanned from their first corner, as before (face 0: 3 0 1 4).
  CHECK(F(0, 0) == 3);
  CHECK(F(0, 1) == 0);
  CHECK(F(0, 2) == 1);
  CHECK(F(1, 0) == 3);
  CHECK(F(1, 1) == 1);
  CHECK(F(1, 2) == 4);
  // Each hexagon's 4 triangles: all turn with the face (normal +z on top, -z below), none has a
  // corner inside another (they tile the L), and their areas add up to the L's area, 3.
  for (int h = 0; h < 2; ++h) {
    const double up = h == 0 ? 1.0 : -1.0;
    const int first = h == 0 ? 2 : 2 + 4 + 2;  // rows: quad (2), hexagon (4), quad (2), hexagon (4)
    double area = 0;
    for (int t = first; t < first + 4; ++t) {
      const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
      const double z = up * (b - a).cross(c - a).z() / 2;
      CHECK(z > 0);
      area += z;
    }
    CHECK(area == doctest::Approx(3.0));
  }
  // Read, the prism is a valid closed surface without self-intersections (the fan had 12 pairs).
  CHECK_NOTHROW(check_input(V, F));
  CHECK(SelfIntersections(F).intersecting_pairs(V).empty());
}

TEST_CASE("triangulate_polygon: the fan where ear clipping does not apply") {
  // A square, a concave arrow, a bow tie (crosses itself: no ear, fanned), an index out of range
  // (fanned, the reader rejects it), and a concave face beyond kMaxEarClipCorners (fanned).
  const std::vector<double> xyz = {0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0,  // square 0-3
                                   1, 1, 0};                           // 4: the square's centre
  std::vector<long long> out;
  triangulate_polygon(xyz.data(), 5, {0, 1, 2, 3}, out);
  CHECK(out == std::vector<long long>{0, 1, 2, 0, 2, 3});
  out.clear();
  triangulate_polygon(xyz.data(), 5, {0, 1, 4, 3}, out);  // the arrow 0-1-4-3: concave at 4
  REQUIRE(out.size() == 6);
  for (size_t t = 0; t < 2; ++t) {  // both triangles turn with the face (+z)
    const double* a = &xyz[3 * out[3 * t]];
    const double* b = &xyz[3 * out[3 * t + 1]];
    const double* c = &xyz[3 * out[3 * t + 2]];
    CHECK((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0);
  }
  out.clear();
  triangulate_polygon(xyz.data(), 5, {0, 2, 1, 3}, out);  // bow tie
  CHECK(out == std::vector<long long>{0, 2, 1, 0, 1, 3});
  out.clear();
  triangulate_polygon(xyz.data(), 5, {0, 1, 7, 3}, out);
  CHECK(out == std::vector<long long>{0, 1, 7, 0, 7, 3});
  // A comb of 2 * 150 corners (concave at every tooth's root), beyond the ear-clipping limit.
  std::vector<double> comb;
  std::vector<long long> face;
  for (int i = 0; i < 150; ++i) {
    comb.insert(comb.end(), {double(i), i % 2 ? 1.0 : 3.0, 0.0});
    face.push_back(i);
  }
  for (int i = 149; i >= 0; --i) {
    comb.insert(comb.end(), {double(i), -1.0, 0.0});
    face.push_back(300 - 1 - i);
  }
  REQUIRE(face.size() > kMaxEarClipCorners);
  out.clear();
  triangulate_polygon(comb.data(), 300, face, out);
  REQUIRE(out.size() == 3 * (face.size() - 2));
  for (size_t t = 0; t < face.size() - 2; ++t) CHECK(out[3 * t] == face[0]);
}
