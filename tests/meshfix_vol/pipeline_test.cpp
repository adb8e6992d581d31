// The whole surface-to-tets pipeline on inputs the suite builds itself. Independent checks:
// U_0 is intersection-free by a brute-force exact test, TetGen's mesh has positive tets (exact)
// whose boundary is exactly F on U_0's vertices, the reverse flow restores face areas (median /
// 99th percentile of |log(area ratio)| against the thesis-derived bounds 0.02 / 0.25) and the
// tets' volume matches the input's winding-number volume.
#include <doctest/doctest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "solid_angle_winding.h"
#include "meshfix_vol/advance_towards_input.h"
#include "meshfix_vol/check_input.h"
#include "meshfix_vol/mesh_io.h"
#include "meshfix_vol/pipeline.h"
#include "meshfix_vol/self_intersections.h"
#include "meshfix_vol/shapes.h"
#include "meshfix_vol/tetrahedralize_components.h"
#include "meshfix_vol/write_tet_mesh.h"
#include "decimate.h"

using namespace meshfix_vol;
using meshfix_vol_test::solid_angle_winding;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

namespace {

K::Point_3 P(const Eigen::MatrixXd& V, int i) { return K::Point_3(V(i, 0), V(i, 1), V(i, 2)); }

// Brute force over all vertex-disjoint face pairs with overlapping bounding boxes, plus pairs
// sharing one vertex (their opposite edges must miss the other triangle).
int brute_force_intersections(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  std::vector<CGAL::Bbox_3> box(static_cast<size_t>(F.rows()));
  std::vector<K::Triangle_3> t;
  for (int f = 0; f < F.rows(); ++f) {
    t.emplace_back(P(V, F(f, 0)), P(V, F(f, 1)), P(V, F(f, 2)));
    box[static_cast<size_t>(f)] = t.back().bbox();
  }
  int count = 0;
  for (int a = 0; a < F.rows(); ++a)
    for (int b = a + 1; b < F.rows(); ++b) {
      if (!CGAL::do_overlap(box[static_cast<size_t>(a)], box[static_cast<size_t>(b)])) continue;
      int shared = 0, sa = -1, sb = -1;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (F(a, i) == F(b, j)) ++shared, sa = i, sb = j;
      if (shared == 0) {
        count += CGAL::do_intersect(t[static_cast<size_t>(a)], t[static_cast<size_t>(b)]);
      } else if (shared == 1) {
        const K::Segment_3 ea(P(V, F(a, (sa + 1) % 3)), P(V, F(a, (sa + 2) % 3)));
        const K::Segment_3 eb(P(V, F(b, (sb + 1) % 3)), P(V, F(b, (sb + 2) % 3)));
        count += CGAL::do_intersect(ea, t[static_cast<size_t>(b)]) || CGAL::do_intersect(eb, t[static_cast<size_t>(a)]);
      }
    }
  return count;
}

double signed_volume(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  double v = 0;
  for (int f = 0; f < F.rows(); ++f)
    v += Eigen::Vector3d(V.row(F(f, 0))).dot(Eigen::Vector3d(V.row(F(f, 1))).cross(Eigen::Vector3d(V.row(F(f, 2))))) / 6;
  return v;
}

void run_and_check(const std::string& name, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  PipelineState s;
  s.V0 = V;
  s.F = F;
  PipelineOptions opt;
  Pipeline::standard(opt, "tets").run(s, {});
  const PipelineReport& r = s.report;
  MESSAGE(name << ": " << r.faces << " faces, " << r.intersecting_pairs << " intersecting pairs, " << r.flow_steps
                << " flow steps, phi " << r.phi_seconds << " s, psi " << r.psi_seconds << " s, " << r.tets << " tets\n"
                << "  |log area ratio| median / p99: U_0 " << r.area_log_ratio_median << " / " << r.area_log_ratio_p99
                << ", V_t* " << r.vtstar_area_log_ratio_median << " / " << r.vtstar_area_log_ratio_p99
                << "\n  Hausdorff to V_0: U_0 " << r.hausdorff_u0 << ", V_t* " << r.hausdorff_vtstar
                << " (bbox diagonal " << r.bbox_diagonal << ")");
  CHECK(r.intersecting_pairs > 0);
  // s.U0 is the map's start after the advance stage: intersection-free by the independent count
  // too; where the weight is 0 (next to the input's intersections) it is Ψ's U_0 bit for bit, where
  // it is 1 Ψ's U_0 moved the fraction advance_s of the way to V_0, and it is no farther from V_0.
  CHECK(brute_force_intersections(s.U0, F) == 0);
  const Eigen::MatrixXd U_psi = s.normalization.invert(s.reverse.U0);
  const Eigen::VectorXd W = advance_weights(F, V.rows(), s.input_pairs);
  CHECK(r.advance_s >= 0);
  CHECK(r.advance_s <= 1);
  int zero = 0, one = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    if (W(i) == 0) {
      ++zero;
      CHECK(std::memcmp(s.U0.row(i).eval().data(), U_psi.row(i).eval().data(), 3 * sizeof(double)) == 0);
    } else if (W(i) == 1) {
      ++one;
      const Eigen::RowVector3d want = U_psi.row(i) + r.advance_s * (V.row(i) - U_psi.row(i));
      CHECK((s.U0.row(i) - want).norm() <= 1e-12 * r.bbox_diagonal);
    }
  }
  CHECK(zero > 0);
  CHECK(r.hausdorff_start <= r.hausdorff_u0 * (1 + 1e-12));
  MESSAGE("  advance: s = " << r.advance_s << " (" << one << " vertices at weight 1, " << zero
                            << " at 0); Hausdorff to V_0 " << r.hausdorff_u0 << " -> " << r.hausdorff_start);
  // Reverse flow restores the intrinsic shape; V_t* alone is far worse.
  CHECK(r.area_log_ratio_median <= 0.02);
  CHECK(r.area_log_ratio_p99 <= 0.25);
  CHECK(r.vtstar_area_log_ratio_p99 > 2 * r.area_log_ratio_p99);
  // Hausdorff distances are reported, not bounded: undoing an overlap must move the surface (the
  // coil's ends by about half a tube radius), so U_0 need not be closer to V_0 than V_t* is.
  CHECK(std::isfinite(r.hausdorff_u0));
  CHECK(std::isfinite(r.hausdorff_vtstar));
  // TetGen: output vertices 0..n-1 are U_0 in order; every tet exactly positive; the boundary
  // is exactly F (each face on one tet, no other boundary face, no face on three tets).
  REQUIRE(s.TT.rows() > 0);
  CHECK(s.TV.topRows(V.rows()) == s.U0);
  int non_positive = 0;
  double volume = 0;
  for (int t = 0; t < s.TT.rows(); ++t) {
    non_positive += CGAL::orientation(P(s.TV, s.TT(t, 0)), P(s.TV, s.TT(t, 1)), P(s.TV, s.TT(t, 2)),
                                      P(s.TV, s.TT(t, 3))) != CGAL::POSITIVE;
    volume += CGAL::to_double(CGAL::volume(P(s.TV, s.TT(t, 0)), P(s.TV, s.TT(t, 1)), P(s.TV, s.TT(t, 2)),
                                           P(s.TV, s.TT(t, 3))));
  }
  CHECK(non_positive == 0);
  CHECK(r.flipped == 0);
  CHECK(check_tet_mesh(s.TV, s.TT, F).ok());
  // The input's signed volume is the integral of its winding number: overlaps count twice, as
  // they must in the consistently overlapping tet mesh. ARAP keeps areas, so volumes agree
  // within a few percent.
  const double v0 = signed_volume(V, F);
  MESSAGE("  tet volume " << volume << ", input winding volume " << v0);
  CHECK(volume == doctest::Approx(v0).epsilon(0.08));
  CHECK(volume == doctest::Approx(signed_volume(s.U0, F)).epsilon(1e-9));
}

}  // namespace

TEST_CASE("coiled capsule whose ends interpenetrate (3D elbow / U case)") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  coiled_capsule(1.0, 0.3, 1.25, 0.35, 150, 10, V, F);
  run_and_check("coiled capsule", V, F);
}

namespace {
bool read_packaged(const std::string& name, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  const std::string path = std::string(MESHFIX_PACKAGED_MESHES) + "/" + name;
  if (!std::filesystem::exists(path)) {
    FAIL("missing " << path << ": install the Debian package libcgal-demo (scripts/install-deps.sh) and reconfigure");
    return false;
  }
  read_mesh(path, V, F);
  return true;
}
}  // namespace

TEST_CASE("public data: CGAL's bull as shipped in libcgal-demo self-intersects") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  if (!read_packaged("bull.off", V, F)) return;
  run_and_check("bull.off (libcgal-demo)", V, F);
}

// Decimation creates self-intersections (thesis Fig. 5.12), but an edge collapse can also fold a
// sheet through its neighbour, and that is ill-posed input: a point is covered by as many
// positive tets as its winding number, so a region of winding -1 cannot be the inside of any tet
// mesh with positive tets (no map Ω exists). CGAL's bull decimated to 750 faces (and to every
// target from 400 to 760 that was tried) is such a case: its 4 intersecting pairs are two sheets
// through the vertices 33 and 39 that cross each other and enclose a sliver of winding -1 near
// (0.417, -0.198, 0.099), about 0.05 long and 1e-8 in volume, next to pieces of the crossing
// faces only (not next to any face centroid, where the check used to look).
TEST_CASE("public data: CGAL's bull decimated to 750 faces folds a sheet through another (ill-posed)") {
  Eigen::MatrixXd V0, V;
  Eigen::MatrixXi F0, F;
  if (!read_packaged("bull.off", V0, F0)) return;
  meshfix_vol_test::decimate(V0, F0, 750, V, F);
  REQUIRE(F.rows() == 750);
  const auto pairs = SelfIntersections(F).intersecting_pairs(V);
  CHECK(pairs.size() == 4);
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("negative winding number (-1 at ("), InvalidInput);
  const InputReport r = check_input(V, F, /*allow_negative_winding=*/true);
  CHECK(r.min_winding == -1);
  CHECK(solid_angle_winding(V, F, r.min_winding_point) == doctest::Approx(-1).epsilon(1e-6));
  // The region is where the intersecting faces are.
  const Eigen::Vector3d a = V.row(F(pairs[0].first, 0));
  CHECK((r.min_winding_point - a).norm() < 0.1);
  // The pipeline refuses it at the check stage, before any flow.
  PipelineState s;
  s.V0 = V;
  s.F = F;
  CHECK_THROWS_AS(Pipeline::standard(PipelineOptions{}, "tets").run(s, {}), InvalidInput);
}

// A decimated mesh that is valid input: CGAL's cow decimated to 1000 faces self-intersects
// (13 pairs) without negative winding anywhere.
TEST_CASE("public data: CGAL's cow decimated to 1000 faces (thesis Fig. 5.12)") {
  Eigen::MatrixXd V0, V;
  Eigen::MatrixXi F0, F;
  if (!read_packaged("cow.off", V0, F0)) return;
  meshfix_vol_test::decimate(V0, F0, 1000, V, F);
  REQUIRE(F.rows() == 1000);
  CHECK(check_input(V, F).min_winding == 0);
  run_and_check("cow.off decimated to 1000 faces", V, F);
}

// Known limitation, measured so that a change is noticed: CGAL's elephant decimated to 400 faces
// (4 intersecting pairs) folds a sheet through another as well (winding -1, rejected by the
// check); let through with allow_negative_winding, cMCF does not remove its intersections (they
// grow to ~50 pairs): the pipeline must fail with a clear message, not hang.
TEST_CASE("public data: a coarse decimation where cMCF does not untangle fails cleanly") {
  Eigen::MatrixXd V0, V;
  Eigen::MatrixXi F0, F;
  if (!read_packaged("elephant.off", V0, F0)) return;
  meshfix_vol_test::decimate(V0, F0, 400, V, F);
  CHECK_THROWS_WITH_AS(check_input(V, F), doctest::Contains("negative winding number (-1"), InvalidInput);
  PipelineState s;
  s.V0 = V;
  s.F = F;
  PipelineOptions opt;
  opt.cmcf.max_steps = 300;
  opt.allow_negative_winding = true;
  CHECK_THROWS_WITH_AS(Pipeline::standard(opt, "tets").run(s, {}), doctest::Contains("did not remove all self-intersections"),
                       std::runtime_error);
  CHECK(s.report.intersecting_pairs == 4);
}

TEST_CASE("tet mesh writers: counts and 1-based indices") {
  Eigen::MatrixXd TV(4, 3);
  TV << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  Eigen::MatrixXi TT(1, 4);
  TT << 0, 1, 2, 3;
  Eigen::MatrixXi F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  const auto dir = std::filesystem::temp_directory_path() / "meshfix_vol_tet_writer";
  std::filesystem::create_directories(dir);
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  write_tet_mesh((dir / "t.mesh").string(), TV, TT, F);
  CHECK(slurp((dir / "t.mesh").string()).find("Tetrahedra\n1\n1 2 3 4 1\n") != std::string::npos);
  write_tet_mesh((dir / "t.msh").string(), TV, TT, F);
  CHECK(slurp((dir / "t.msh").string()).find("5 4 2 2 1 1 2 3 4\n") != std::string::npos);
  write_tet_mesh((dir / "t.vtk").string(), TV, TT, F);
  CHECK(slurp((dir / "t.vtk").string()).find("CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n") != std::string::npos);
  const auto written = write_tet_mesh((dir / "t.node").string(), TV, TT, F);
  CHECK(written.size() == 3);
  CHECK(slurp((dir / "t.ele").string()) == "1 4 0\n0 0 1 2 3\n");
  CHECK_THROWS_AS(write_tet_mesh((dir / "t.xyz").string(), TV, TT, F), MeshIoError);
}

namespace {
// Appends (V2, F2) to (V, F) as a separate component.
void append_component(Eigen::MatrixXd& V, Eigen::MatrixXi& F, const Eigen::MatrixXd& V2, const Eigen::MatrixXi& F2) {
  const Eigen::Index nv = V.rows(), nf = F.rows();
  V.conservativeResize(nv + V2.rows(), 3);
  V.bottomRows(V2.rows()) = V2;
  F.conservativeResize(nf + F2.rows(), 3);
  F.bottomRows(F2.rows()) = F2.array() + static_cast<int>(nv);
}

// The standard pipeline through TetGen on (V, F), default options.
PipelineState through_tets(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  PipelineState s;
  s.V0 = V;
  s.F = F;
  Pipeline::standard(PipelineOptions{}, "tets").run(s, {});
  return s;
}

// How many tets of (TV, TT) contain p strictly inside (exact orientation tests).
int tets_containing(const Eigen::MatrixXd& TV, const Eigen::MatrixXi& TT, const Eigen::Vector3d& p) {
  const K::Point_3 q(p.x(), p.y(), p.z());
  static const int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  int n = 0;
  for (Eigen::Index t = 0; t < TT.rows(); ++t) {
    bool inside = true;
    for (const auto& fc : kFace)
      inside = inside && CGAL::orientation(P(TV, TT(t, fc[0])), P(TV, TT(t, fc[1])), P(TV, TT(t, fc[2])), q) ==
                             CGAL::NEGATIVE;
    n += inside;
  }
  return n;
}
}  // namespace

TEST_CASE("components that intersect only each other: meshed one by one, covering = winding number") {
  // Three capsules, each embedded on its own: one along x, one along y crossing it, and a short
  // one inside the crossing (winding 3 there). No flow can be needed, and one TetGen call cannot
  // take the surface (its faces cross).
  Eigen::MatrixXd V, V2;
  Eigen::MatrixXi F, F2;
  tube_mesh([](double s) { return Eigen::Vector3d(-2 + 4 * s, 0, 0); }, 0.5, 24, 16, 4, V, F);
  tube_mesh([](double s) { return Eigen::Vector3d(0.1, -2 + 4 * s, 0.05); }, 0.45, 24, 16, 4, V2, F2);
  append_component(V, F, V2, F2);
  tube_mesh([](double s) { return Eigen::Vector3d(-0.02, 0.03, -0.3 + 0.6 * s); }, 0.2, 8, 12, 3, V2, F2);
  append_component(V, F, V2, F2);
  REQUIRE(brute_force_intersections(V, F) > 0);

  const PipelineState s = through_tets(V, F);
  const PipelineReport& r = s.report;
  CHECK(r.components_meshed_apart == 3);
  CHECK(r.intersecting_pairs > 0);
  CHECK(r.flow_steps == 0);
  CHECK(s.U0 == V);  // no flow: the input itself, bit for bit
  REQUIRE(s.TT.rows() > 0);
  CHECK(s.TV.topRows(V.rows()) == V);
  CHECK(check_tet_mesh(s.TV, s.TT, F).ok());
  int non_positive = 0;
  for (int t = 0; t < s.TT.rows(); ++t)
    non_positive += CGAL::orientation(P(s.TV, s.TT(t, 0)), P(s.TV, s.TT(t, 1)), P(s.TV, s.TT(t, 2)),
                                      P(s.TV, s.TT(t, 3))) != CGAL::POSITIVE;
  CHECK(non_positive == 0);
  // The consistent overlap: at points inside one, two and three capsules (and outside), the
  // number of tets containing the point equals the surface's winding number there (independent
  // solid-angle sum).
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j)
      for (int k = 0; k < 5; ++k) {
        const Eigen::Vector3d p(-1.23 + 0.31 * i, -1.17 + 0.29 * j, -0.47 + 0.23 * k);
        const double w = solid_angle_winding(V, F, p);
        const double nearest = std::round(w);
        if (std::abs(w - nearest) > 0.05) continue;  // too close to the surface to decide in float64
        CHECK(tets_containing(s.TV, s.TT, p) == static_cast<int>(nearest));
        if (nearest >= 0 && nearest <= 3) ++counts[static_cast<int>(nearest)];
      }
  MESSAGE("sample points by winding number 0/1/2/3: " << counts[0] << "/" << counts[1] << "/" << counts[2] << "/"
                                                       << counts[3]);
  CHECK(counts[2] > 0);
  CHECK(counts[3] > 0);
}

TEST_CASE("components_apart: not for one self-intersecting component, nor with an inside-out component") {
  Eigen::MatrixXd V, V2;
  Eigen::MatrixXi F, F2;
  coiled_capsule(1.0, 0.3, 1.25, 0.35, 150, 10, V, F);
  const SelfIntersections coil(F);
  ComponentsApart a = components_apart(V, F, coil.intersecting_pairs(V));
  CHECK(a.components == 1);
  CHECK(a.within_pairs > 0);
  CHECK_FALSE(a.apart);
  // Two crossing capsules apart; with the second one turned inside out (a cavity-like component),
  // no longer.
  tube_mesh([](double s) { return Eigen::Vector3d(-2 + 4 * s, 0, 0); }, 0.5, 24, 16, 4, V, F);
  tube_mesh([](double s) { return Eigen::Vector3d(0.1, -2 + 4 * s, 0.05); }, 0.45, 24, 16, 4, V2, F2);
  append_component(V, F, V2, F2);
  const SelfIntersections two(F);
  a = components_apart(V, F, two.intersecting_pairs(V));
  CHECK(a.components == 2);
  CHECK(a.cross_pairs > 0);
  CHECK(a.within_pairs == 0);
  CHECK(a.apart);
  Eigen::MatrixXi Fi = F;
  for (Eigen::Index f = F.rows() - F2.rows(); f < F.rows(); ++f) std::swap(Fi(f, 1), Fi(f, 2));
  const SelfIntersections inverted(Fi);
  a = components_apart(V, Fi, inverted.intersecting_pairs(V));
  CHECK(a.inside_out == 1);
  CHECK_FALSE(a.apart);
}

TEST_CASE("components partly apart: the self-intersecting one flows, the others stay, covering = winding number") {
  // The coiled capsule (its ends pass through its coil) and a small capsule set through its tube
  // (an "eye"): cMCF on the whole would shrink the small one to a point; only the coil flows.
  Eigen::MatrixXd V, V2;
  Eigen::MatrixXi F, F2;
  coiled_capsule(1.0, 0.3, 1.25, 0.35, 150, 10, V, F);
  const Eigen::Index coil_vertices = V.rows();
  tube_mesh([](double s) { return Eigen::Vector3d(1.0 - 0.5 + 1.0 * s, -0.1, 0.0); }, 0.12, 8, 10, 3, V2, F2);
  append_component(V, F, V2, F2);
  const PipelineState s = through_tets(V, F);
  const PipelineReport& r = s.report;
  CHECK(r.components_flowed == 1);
  CHECK(r.components_meshed_apart == 1);
  CHECK(r.flow_steps > 0);
  REQUIRE(s.part);
  CHECK(s.part->F.rows() == F.rows() - F2.rows());
  // The small capsule stays at the input bit for bit; the coil is Ψ's (advanced) U_0.
  CHECK(s.U0.bottomRows(V2.rows()) == V2);
  REQUIRE(s.part_vertices.size() == static_cast<size_t>(coil_vertices));
  int moved_right = 0;
  for (size_t i = 0; i < s.part_vertices.size(); ++i) moved_right += s.U0.row(s.part_vertices[i]) == s.part->U0.row(static_cast<Eigen::Index>(i));
  CHECK(moved_right == coil_vertices);
  CHECK(brute_force_intersections(s.part->U0, s.part->F) == 0);
  REQUIRE(s.TT.rows() > 0);
  CHECK(s.TV.topRows(V.rows()) == s.U0);
  CHECK(check_tet_mesh(s.TV, s.TT, F).ok());
  // Where the capsules overlap at U_0, the tets cover twice: U_0's winding number, counted
  // independently.
  int twice = 0;
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) {
        const Eigen::Vector3d p(0.45 + 0.1 * i, -0.3 + 0.1 * j, -0.2 + 0.1 * k);
        const double w = solid_angle_winding(s.U0, F, p);
        if (std::abs(w - std::round(w)) > 0.05) continue;
        CHECK(tets_containing(s.TV, s.TT, p) == static_cast<int>(std::round(w)));
        twice += std::round(w) == 2;
      }
  CHECK(twice > 0);
}

TEST_CASE("tetrahedralize_groups: groups that share a vertex are refused") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  coiled_capsule(1.0, 0.3, 1.25, 0.35, 40, 8, V, F);
  std::vector<int> group(static_cast<size_t>(F.rows()), 0);
  for (size_t f = group.size() / 2; f < group.size(); ++f) group[f] = 1;  // one surface cut in two
  Eigen::MatrixXd TV;
  Eigen::MatrixXi TT;
  CHECK_THROWS_WITH_AS(tetrahedralize_groups(V, F, group, TetrahedralizeOptions{}, TV, TT),
                       doctest::Contains("is in groups 0 and 1"), std::invalid_argument);
}
