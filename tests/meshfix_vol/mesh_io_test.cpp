// Mesh files: every format round-trips a mesh (binary STL to float precision), readers accept
// the variants real files use and reject malformed files with a message naming the file.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "meshfix_vol/mesh_io.h"
#include "meshfix_vol/shapes.h"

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
  for (const auto& [name, binary] : {std::pair{"m.obj", false}, {"m.off", false}, {"m.ply", false},
                                     {"mb.ply", true}, {"m.stl", false}, {"mb.stl", true}}) {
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
  CHECK_THROWS_WITH_AS(read_mesh(tmp("trunc.ply"), V, F), doctest::Contains("ends inside"), MeshIoError);
}
