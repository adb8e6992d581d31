// The independent validator: a valid Ω output passes; each single mutation of it (one flipped
// tet, one boundary vertex moved by one ulp, one missing or one extra boundary face, one
// non-manifold vertex) is caught by the requirement it breaks; the CLI entry point reads every
// output format and answers 0 / 1 / 2.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>

#include "bar_fixture.h"
#include "meshfix_vol_map/check_volume_mesh.h"
#include "meshfix_vol_map/map_to_input.h"
#include "meshfix_vol_map/read_surface_mesh.h"
#include "meshfix_vol_map/run_check.h"
#include "meshfix_vol_map/tet_mesh_io.h"
#include "meshfix_vol_map/tetrahedralize_surface.h"

using namespace meshfix_vol_map;

namespace {

struct Mapped {
  BarCase c;
  Eigen::MatrixXd TV;
  Eigen::MatrixXi T;
};

const Mapped& mapped_bar() {
  static const Mapped m = [] {
    Mapped r;
    r.c = make_bar_case();
    const MapToInputResult res = map_to_input(r.c.TU, r.c.TT, r.c.V0, r.c.bar.F);
    REQUIRE_MESSAGE(res.valid, res.message);
    r.TV = res.TV;
    r.T = res.T;
    return r;
  }();
  return m;
}

// A tet of T with a face on the boundary (its corner opposite that face in `corner`).
int boundary_tet(const Eigen::MatrixXi& T, int n) {
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    int on = 0;
    for (int k = 0; k < 4; ++k) on += T(t, k) < n;
    if (on == 3) return static_cast<int>(t);
  }
  return -1;
}

std::string tmp_dir() {
  static std::string dir = [] {
    char tmpl[] = "/tmp/meshfix_vol_map_test_XXXXXX";
    const char* d = mkdtemp(tmpl);
    REQUIRE(d);
    return std::string(d);
  }();
  return dir;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void write_off(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  FILE* f = std::fopen(path.c_str(), "w");
  REQUIRE(f);
  std::fprintf(f, "OFF\n%ld %ld 0\n", long(V.rows()), long(F.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) std::fprintf(f, "%.17g %.17g %.17g\n", V(i, 0), V(i, 1), V(i, 2));
  for (Eigen::Index i = 0; i < F.rows(); ++i) std::fprintf(f, "3 %d %d %d\n", F(i, 0), F(i, 1), F(i, 2));
  std::fclose(f);
}

int check_files(const std::string& mesh, const std::string& input, std::string* json = nullptr) {
  const std::string out_path = tmp_dir() + "/verdict.json";
  FILE* out = std::fopen(out_path.c_str(), "w");
  FILE* err = std::fopen("/dev/null", "w");
  const int rc = run_check(mesh, input, out, err);
  std::fclose(out);
  std::fclose(err);
  if (json) {
    std::ifstream in(out_path);
    json->assign(std::istreambuf_iterator<char>(in), {});
  }
  return rc;
}

}  // namespace

TEST_CASE("validator: the Ω output of the bent bar is valid") {
  const Mapped& m = mapped_bar();
  const VolumeMeshCheck v = check_volume_mesh(m.TV, m.T, m.c.V0, m.c.bar.F);
  CHECK(v.valid);
  CHECK(v.errors.empty());
  CHECK(v.max_boundary_deviation == 0.0);
  CHECK(v.num_input_faces == m.c.bar.F.rows());
}

TEST_CASE("validator mutation: one flipped tet") {
  const Mapped& m = mapped_bar();
  Eigen::MatrixXi T = m.T;
  std::swap(T(17, 1), T(17, 2));
  const VolumeMeshCheck v = check_volume_mesh(m.TV, T, m.c.V0, m.c.bar.F);
  CHECK_FALSE(v.valid);
  CHECK(v.negative_tets == 1);
  CHECK(v.inconsistent_faces >= 1);
}

TEST_CASE("validator mutation: one boundary vertex moved by one ulp") {
  const Mapped& m = mapped_bar();
  Eigen::MatrixXd TV = m.TV;
  TV(7, 2) = std::nextafter(TV(7, 2), INFINITY);
  const VolumeMeshCheck v = check_volume_mesh(TV, m.T, m.c.V0, m.c.bar.F);
  CHECK_FALSE(v.valid);
  CHECK(v.boundary_vertex_mismatches == 1);
  CHECK(v.max_boundary_deviation > 0);
  CHECK(v.inverted() == 0);  // nothing else is wrong
  // ... and through a file written with 17 significant digits.
  const std::string mesh = tmp_dir() + "/ulp.mesh", input = tmp_dir() + "/bar.off";
  write_off(input, m.c.V0, m.c.bar.F);
  std::string error;
  REQUIRE(write_tet_mesh(mesh, TV, m.T, error));
  CHECK(check_files(mesh, input) == 1);
}

TEST_CASE("validator mutation: one missing and one extra boundary face") {
  const Mapped& m = mapped_bar();
  const int n = static_cast<int>(m.c.V0.rows());
  SUBCASE("the input has a triangle the mesh lacks") {
    Eigen::MatrixXi F(m.c.bar.F.rows() + 1, 3);
    F << m.c.bar.F, Eigen::RowVector3i(0, 1, n - 1);
    const VolumeMeshCheck v = check_volume_mesh(m.TV, m.T, m.c.V0, F);
    CHECK_FALSE(v.valid);
    CHECK(v.missing_boundary_faces == 1);
    CHECK(v.extra_boundary_faces == 0);
  }
  SUBCASE("the mesh has a boundary face the input lacks") {
    const Eigen::MatrixXi F = m.c.bar.F.bottomRows(m.c.bar.F.rows() - 1);
    const VolumeMeshCheck v = check_volume_mesh(m.TV, m.T, m.c.V0, F);
    CHECK_FALSE(v.valid);
    CHECK(v.extra_boundary_faces == 1);
    CHECK(v.missing_boundary_faces == 0);
  }
  SUBCASE("a tet on the boundary removed from the mesh") {
    const int t = boundary_tet(m.T, n);
    REQUIRE(t >= 0);
    Eigen::MatrixXi T(m.T.rows() - 1, 4);
    T << m.T.topRows(t), m.T.bottomRows(m.T.rows() - t - 1);
    const VolumeMeshCheck v = check_volume_mesh(m.TV, T, m.c.V0, m.c.bar.F);
    CHECK_FALSE(v.valid);
    CHECK(v.missing_boundary_faces == 1);
    CHECK(v.extra_boundary_faces == 3);
  }
  SUBCASE("a boundary face reversed in the input") {
    Eigen::MatrixXi F = m.c.bar.F;
    std::swap(F(3, 0), F(3, 1));
    const VolumeMeshCheck v = check_volume_mesh(m.TV, m.T, m.c.V0, F);
    CHECK_FALSE(v.valid);
    CHECK(v.reversed_boundary_faces == 1);
  }
}

TEST_CASE("validator mutation: one non-manifold vertex (two cubes sharing a corner)") {
  // Two TetGen cubes, the second shifted by (1, 1, 1) so one corner coincides; that corner is
  // merged into one vertex. Boundary, faces and orientation are all right; only that vertex's
  // star falls into two face-connected components.
  const BarSurface cube = make_bar_surface(1, 1, 1, 2);
  Eigen::MatrixXd CV;
  Eigen::MatrixXi CT;
  std::string error;
  REQUIRE(tetrahedralize_surface(cube.P, cube.F, "pq1.5Y", CV, CT, error));
  const int ns = static_cast<int>(cube.P.rows()), nc = static_cast<int>(CV.rows());
  int corner_a = -1, corner_b = -1;  // (1, .5, .5) in the first, (0, -.5, -.5) in the second
  for (int i = 0; i < ns; ++i) {
    if (cube.P.row(i) == Eigen::RowVector3d(1, 0.5, 0.5)) corner_a = i;
    if (cube.P.row(i) == Eigen::RowVector3d(0, -0.5, -0.5)) corner_b = i;
  }
  REQUIRE(corner_a >= 0);
  REQUIRE(corner_b >= 0);
  // Vertex order: first cube's surface, second cube's surface without its corner, then interiors.
  std::vector<int> map_a(nc), map_b(nc);
  int next = 0;
  for (int i = 0; i < ns; ++i) map_a[i] = next++;
  for (int i = 0; i < ns; ++i) map_b[i] = i == corner_b ? map_a[corner_a] : next++;
  const int n = next;
  for (int i = ns; i < nc; ++i) map_a[i] = next++;
  for (int i = ns; i < nc; ++i) map_b[i] = next++;
  Eigen::MatrixXd TV(next, 3);
  for (int i = 0; i < nc; ++i) {
    TV.row(map_a[i]) = CV.row(i);
    if (i != corner_b) TV.row(map_b[i]) = CV.row(i) + Eigen::RowVector3d(1, 1, 1);
  }
  Eigen::MatrixXi T(2 * CT.rows(), 4), F(2 * cube.F.rows(), 3);
  for (Eigen::Index t = 0; t < CT.rows(); ++t)
    for (int k = 0; k < 4; ++k) T(t, k) = map_a[CT(t, k)], T(CT.rows() + t, k) = map_b[CT(t, k)];
  for (Eigen::Index f = 0; f < cube.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) F(f, k) = map_a[cube.F(f, k)], F(cube.F.rows() + f, k) = map_b[cube.F(f, k)];
  const Eigen::MatrixXd V0 = TV.topRows(n);
  const VolumeMeshCheck v = check_volume_mesh(TV, T, V0, F);
  CHECK_FALSE(v.valid);
  CHECK(v.non_manifold_vertices == 1);
  CHECK(v.inverted() == 0);
  CHECK(v.missing_boundary_faces == 0);
  CHECK(v.extra_boundary_faces == 0);
  CHECK(v.boundary_vertex_mismatches == 0);
  // Each cube alone is valid: the verdict is about the pinch, not the cubes.
  CHECK(check_volume_mesh(CV, CT, cube.P, cube.F).valid);
}

TEST_CASE("validator: duplicated tet and unused vertex") {
  const Mapped& m = mapped_bar();
  Eigen::MatrixXi T(m.T.rows() + 1, 4);
  T << m.T, m.T.row(5);
  VolumeMeshCheck v = check_volume_mesh(m.TV, T, m.c.V0, m.c.bar.F);
  CHECK_FALSE(v.valid);
  CHECK(v.inconsistent_faces + v.overshared_faces > 0);
  Eigen::MatrixXd TV(m.TV.rows() + 1, 3);
  TV << m.TV, Eigen::RowVector3d(100, 100, 100);
  v = check_volume_mesh(TV, m.T, m.c.V0, m.c.bar.F);
  CHECK_FALSE(v.valid);
  CHECK(v.unused_vertices == 1);
}

TEST_CASE("tet mesh files: every format round-trips bit-identically and checks valid") {
  const Mapped& m = mapped_bar();
  const std::string input = tmp_dir() + "/bar_in.off";
  write_off(input, m.c.V0, m.c.bar.F);
  for (const char* ext : {"mesh", "msh", "vtk", "node"}) {
    CAPTURE(ext);
    const std::string path = tmp_dir() + "/bar." + ext;
    std::string error;
    REQUIRE_MESSAGE(write_tet_mesh(path, m.TV, m.T, error), error);
    Eigen::MatrixXd TV;
    Eigen::MatrixXi T;
    REQUIRE_MESSAGE(read_tet_mesh(path, TV, T, error), error);
    CHECK(TV.rows() == m.TV.rows());
    CHECK(std::memcmp(TV.data(), m.TV.data(), sizeof(double) * TV.size()) == 0);
    CHECK(T == m.T);
    std::string json;
    CHECK(check_files(path, input, &json) == 0);
    CHECK(json.find("\"valid\": true") != std::string::npos);
  }
  // the .ele name works as well as the .node name
  CHECK(check_files(tmp_dir() + "/bar.ele", input) == 0);
}

TEST_CASE("tet mesh files written by other tools: Medit, Gmsh 2.2, VTK 5.1, 1-based TetGen") {
  // One positive unit tet and its outward surface.
  const std::string dir = tmp_dir();
  write_text(dir + "/tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  write_text(dir + "/t1.mesh",
             "MeshVersionFormatted 1\n# comment\nDimension\n3\nVertices\n4\n0 0 0 1\n1 0 0 1\n0 1 0 1\n"
             "0 0 1 1\nTriangles\n1\n1 3 2 5\nTetrahedra\n1\n1 2 3 4 0\nCorners\n1\n1\nEnd\n");
  write_text(dir + "/t2.msh",
             "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 1 \"v\"\n$EndPhysicalNames\n"
             "$Nodes\n4\n10 0 0 0\n20 1 0 0\n30 0 1 0\n40 0 0 1\n$EndNodes\n$Elements\n2\n"
             "1 2 2 0 1 10 30 20\n2 4 2 1 1 10 20 30 40\n$EndElements\n");
  write_text(dir + "/t3.vtk",
             "# vtk DataFile Version 5.1\nunit tet\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n"
             "0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 3 7\nOFFSETS vtktypeint64\n0 3 7\nCONNECTIVITY vtktypeint64\n"
             "0 2 1 0 1 2 3\nCELL_TYPES 2\n5\n10\nPOINT_DATA 4\nSCALARS s float 1\nLOOKUP_TABLE default\n1 2 3 4\n");
  write_text(dir + "/t4.node", "# nodes\n4 3 1 1\n1 0 0 0 7 1\n2 1 0 0 7 1\n3 0 1 0 7 1\n4 0 0 1 7 1\n");
  write_text(dir + "/t4.ele", "1 4 1\n1 1 2 3 4 5\n");
  for (const char* f : {"t1.mesh", "t2.msh", "t3.vtk", "t4.node"}) {
    CAPTURE(f);
    std::string json;
    CHECK(check_files(dir + "/" + f, dir + "/tet.off", &json) == 0);
  }
  // A flipped tet in a foreign file is invalid (1), not unreadable.
  write_text(dir + "/flip.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n"
                                 "0 0 1 0\nTetrahedra\n1\n2 1 3 4 0\nEnd\n");
  CHECK(check_files(dir + "/flip.mesh", dir + "/tet.off") == 1);
}

TEST_CASE("run_check: unreadable inputs answer 2 with a JSON error") {
  const std::string dir = tmp_dir();
  write_text(dir + "/tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  write_text(dir + "/bad.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 zero 0\n");
  write_text(dir + "/trunc.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n");
  write_text(dir + "/bin.vtk", "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET UNSTRUCTURED_GRID\n");
  // A count far beyond the file's size must be refused before anything is allocated.
  write_text(dir + "/huge.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n999999999999\n0 0 0 0\n");
  write_text(dir + "/huge.vtk", "# vtk DataFile Version 5.1\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n"
                                "0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 4\nOFFSETS vtktypeint64\n0 99\nCONNECTIVITY vtktypeint64\n"
                                "0 1 2 3\nCELL_TYPES 1\n10\n");
  // Files that would be misread (#17: never VALID for a file not fully understood): a second
  // section that would replace the first, Gmsh 4.0 (laid out unlike 4.1). An OFF with face colours
  // is read as meshfix-vol reads it (the rest of a face's line skipped: #16).
  const std::string tet_vertices = "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n";
  write_text(dir + "/twice.mesh", "MeshVersionFormatted 2\nDimension 3\n" + tet_vertices + tet_vertices +
                                      "Tetrahedra\n1\n1 2 3 4 0\nEnd\n");
  write_text(dir + "/v40.msh", "$MeshFormat\n4.0 0 8\n$EndMeshFormat\n$Nodes\n1 4\n1 3 0 4\n1 0 0 0\n"
                               "2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n$Elements\n1 1\n1 3 4 1\n1 1 2 3 4\n"
                               "$EndElements\n");
  write_text(dir + "/twice.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                                 "POINTS 4 double\n9 9 9 1 0 0 0 1 0 0 0 1\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\n"
                                 "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n");
  write_text(dir + "/colours.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n"
                                   "3 1 2 3 255 0 0\n");
  // Found by fuzz_medit / fuzz_tetgen: no vertices at all, a count with a NUL inside ("1\0...").
  write_text(dir + "/novert.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n0\nTetrahedra\n1\n1 2 3 4 0\nEnd\n");
  write_text(dir + "/nul.mesh", std::string("MeshVersionFormatted 2\nDimension 3\n") + tet_vertices +
                                    std::string("Tetrahedra\n1\0x\n1 2 3 4 0\nEnd\n", 29));
  std::string json;
  write_text(dir + "/ok_tet.mesh", "MeshVersionFormatted 2\nDimension 3\n" + tet_vertices + "Tetrahedra\n1\n1 2 3 4 0\nEnd\n");
  CHECK(check_files(dir + "/ok_tet.mesh", dir + "/tet.off") == 0);  // what the bad ones are made of reads
  CHECK(check_files(dir + "/ok_tet.mesh", dir + "/colours.off", &json) == 0);
  for (const char* f : {"bad.mesh", "trunc.msh", "bin.vtk", "missing.mesh", "x.stl", "t.obj", "huge.mesh", "huge.vtk",
                        "twice.mesh", "v40.msh", "twice.vtk", "novert.mesh", "nul.mesh"}) {
    CAPTURE(f);
    CHECK(check_files(dir + "/" + f, dir + "/tet.off", &json) == 2);
    CHECK(json.find("\"readable\": false") != std::string::npos);
  }
  write_text(dir + "/ok.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n"
                               "0 0 1 0\nTetrahedra\n1\n1 2 3 4 0\nEnd\n");
  CHECK(check_files(dir + "/ok.mesh", dir + "/nothere.off") == 2);
  const char* argv_bad[] = {"meshfix-check", "ok.mesh"};
  CHECK(check_main(2, argv_bad) == 2);
  const char* argv_help[] = {"meshfix-check", "--help"};
  CHECK(check_main(2, argv_help) == 0);
}

namespace {
// Strict UTF-8 (RFC 3629): no overlong forms, surrogates or code points above U+10FFFF.
bool is_valid_utf8(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    size_t len = c < 0x80 ? 1 : (c >= 0xC2 && c <= 0xDF) ? 2 : (c >= 0xE0 && c <= 0xEF) ? 3
               : (c >= 0xF0 && c <= 0xF4) ? 4 : 0;
    if (!len || i + len > s.size()) return false;
    for (size_t k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return false;
    const unsigned char d = len > 1 ? static_cast<unsigned char>(s[i + 1]) : 0;
    if ((c == 0xE0 && d < 0xA0) || (c == 0xED && d > 0x9F) || (c == 0xF0 && d < 0x90) || (c == 0xF4 && d > 0x8F))
      return false;
    i += len;
  }
  return true;
}
}  // namespace

// Issue #17: hostile headers (counts near INT64_MAX, INT64_MIN indices, an attribute count that
// wrapped `nattr + 1`) made the readers overflow, abort, or read a TetGen file as VALID. Every
// header field is now validated before it is used; a file not fully understood is unreadable (2).
TEST_CASE("tet mesh readers: hostile headers are unreadable (2), never VALID") {
  const std::string dir = tmp_dir();
  write_text(dir + "/tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const std::string vtk_head = "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n"
                               "0 0 0 1 0 0 0 1 0 0 0 1\n";
  const std::string node = "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n";
  const std::string ele = "1 4 0\n1 1 2 3 4\n";
  struct Case {
    const char* name;
    std::string text, ele;  // ele: the .ele beside a .node
  };
  const Case cases[] = {
      {"cells_max.vtk", vtk_head + "CELLS 9223372036854775807 9223372036854775807\n4 0 1 2 3\nCELL_TYPES 1\n10\n", ""},
      {"cells_sum.vtk", vtk_head + "CELLS 1 9223372036854775800\n4 0 1 2 3\nCELL_TYPES 1\n10\n", ""},
      {"record_max.vtk", vtk_head + "CELLS 1 5\n9223372036854775807 0 1 2 3\nCELL_TYPES 1\n10\n", ""},
      {"record_long.vtk", vtk_head + "CELLS 1 6\n4 0 1 2 3 7\nCELL_TYPES 1\n10\n", ""},
      {"points_type.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 garbage\n"
                          "0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n", ""},
      {"offsets0.vtk", vtk_head + "CELLS 2 4\nOFFSETS vtktypeint64\n1 4\nCONNECTIVITY vtktypeint64\n0 1 2 3\n"
                                  "CELL_TYPES 1\n10\n", ""},
      {"attr_max.node", "4 3 9223372036854775807 1\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n", ele},
      {"attr_neg.node", "4 3 -1 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n", ele},
      {"markers2.node", "4 3 0 2\n1 0 0 0 0 0\n2 1 0 0 0 0\n3 0 1 0 0 0\n4 0 0 1 0 0\n", ele},
      {"base5.node", "4 3 0 0\n5 0 0 0\n6 1 0 0\n7 0 1 0\n8 0 0 1\n", "1 4 0\n1 5 6 7 8\n"},
      {"trailing.node", node + "5 9 9 9\n", ele},
      {"ele_attr_max.node", node, "1 4 9223372036854775807\n1 1 2 3 4\n"},
      {"ele_trailing.node", node, ele + "2 1 2 3 4\n"},
      {"ele_sequence.node", node, "1 4 0\n7 1 2 3 4\n"},
      {"index_min.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
                         "Tetrahedra\n1\n-9223372036854775808 2 3 4 0\nEnd\n", ""},
      {"index_max.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
                         "Tetrahedra\n1\n9223372036854775807 2 3 4 0\nEnd\n", ""},
      {"ntags.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n"
                    "$Elements\n1\n1 4 -1 1 2 3 4\n$EndElements\n", ""},
      {"blocks.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n"
                     "0 0 1\n$EndNodes\n$Elements\n1 7 1 7\n3 1 4 1\n1 1 2 3 4\n$EndElements\n", ""},
      {"blocks_max.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n9223372036854775807 4 1 4\n$EndNodes\n", ""},
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    write_text(dir + "/" + c.name, c.text);
    if (!c.ele.empty()) {
      const std::string stem = std::string(c.name).substr(0, std::string(c.name).size() - 5);
      write_text(dir + "/" + stem + ".ele", c.ele);
    }
    std::string json;
    CHECK(check_files(dir + "/" + c.name, dir + "/tet.off", &json) == 2);
    CHECK(json.find("\"readable\": false") != std::string::npos);
  }
  // The well-formed variants of the same files stay valid (0).
  write_text(dir + "/good.node", node);
  write_text(dir + "/good.ele", ele);
  CHECK(check_files(dir + "/good.node", dir + "/tet.off") == 0);
  write_text(dir + "/good.vtk", vtk_head + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n");
  CHECK(check_files(dir + "/good.vtk", dir + "/tet.off") == 0);
}

// Issue #17: raw non-UTF-8 bytes of a bad file (or path) were copied into the JSON verdict.
TEST_CASE("run_check: the JSON verdict is valid UTF-8 whatever the file holds") {
  const std::string dir = tmp_dir();
  write_text(dir + "/tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  write_text(dir + "/raw.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n1 0 \xff\xfe\xc3 0\n");
  write_text(dir + "/bad\xe9name.mesh", "junk\n");
  write_text(dir + "/ok\xc3\xa9.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n"
                                       "0 1 0 0\n0 0 1 0\nTetrahedra\n1\n1 2 3 4 0\nEnd\n");
  write_text(dir + "/surr\xed\xa0\x80.mesh", "x\n");
  for (const std::string f : {"raw.mesh", "bad\xe9name.mesh", "surr\xed\xa0\x80.mesh"}) {
    CAPTURE(f);
    std::string json;
    CHECK(check_files(dir + "/" + f, dir + "/tet.off", &json) == 2);
    CHECK(is_valid_utf8(json));
    CHECK(json.find("\xef\xbf\xbd") != std::string::npos);  // U+FFFD in place of the bad bytes
  }
  std::string json;
  CHECK(check_files(dir + "/ok\xc3\xa9.mesh", dir + "/tet.off", &json) == 0);
  CHECK(is_valid_utf8(json));
  CHECK(json.find("ok\xc3\xa9.mesh") != std::string::npos);  // valid UTF-8 is kept as is
}

TEST_CASE("surface readers agree: OBJ, OFF, PLY (ASCII and binary), STL (welded)") {
  const std::string dir = tmp_dir();
  write_text(dir + "/s.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  write_text(dir + "/s.obj", "# tet\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nf 1/1 3/1 2/1\nf 1//1 2//1 4//1\n"
                             "f -4 -1 -2\nf 2 3 4\n");
  write_text(dir + "/s.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                             "property float z\nproperty uchar red\nelement face 4\nproperty list uchar int vertex_indices\n"
                             "end_header\n0 0 0 9\n1 0 0 9\n0 1 0 9\n0 0 1 9\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  {
    std::string b = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
                    "property double z\nelement face 4\nproperty list uchar uint vertex_indices\nend_header\n";
    const double p[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    b.append(reinterpret_cast<const char*>(p), sizeof p);
    const unsigned f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (const auto& t : f) {
      b.push_back(3);
      b.append(reinterpret_cast<const char*>(t), sizeof t);
    }
    write_text(dir + "/b.ply", b);
    std::string s(80, ' ');
    const unsigned n = 4;
    s.append(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : f) {
      float rec[12] = {0};
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k) rec[3 + 3 * c + k] = static_cast<float>(p[3 * t[c] + k]);
      s.append(reinterpret_cast<const char*>(rec), sizeof rec);
      s.append(2, '\0');
    }
    write_text(dir + "/s.stl", s);
  }
  Eigen::MatrixXd V0, V;
  Eigen::MatrixXi F0, F;
  std::string error;
  REQUIRE(read_surface_mesh(dir + "/s.off", V0, F0, error));
  for (const char* f : {"s.obj", "s.ply", "b.ply", "s.stl"}) {
    CAPTURE(f);
    REQUIRE_MESSAGE(read_surface_mesh(dir + "/" + f, V, F, error), error);
    REQUIRE(V.rows() == 4);
    REQUIRE(F.rows() == 4);
    // Same triangles corner by corner; STL numbers its welded vertices by first appearance.
    for (int f = 0; f < 4; ++f)
      for (int k = 0; k < 3; ++k) CHECK(V.row(F(f, k)) == V0.row(F0(f, k)));
    if (std::string(f) != "s.stl") {
      CHECK(V == V0);
      CHECK(F == F0);
    }
  }
  write_text(dir + "/bad.obj", "v 0 0 0\nf 1 2 3\n");
  CHECK_FALSE(read_surface_mesh(dir + "/bad.obj", V, F, error));
  CHECK(error.find("refers to vertex") != std::string::npos);
}
