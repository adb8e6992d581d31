// meshfix-vol-apps: the applications of thesis §5.5 on a tetrahedral mesh (volumetric geodesic
// distance by the heat method, biharmonic weights with Dirichlet conditions), written as VTK point
// fields; --demo runs the bent-bar comparison against a mesh that glues the overlap.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "rt_resample/atomic_output.h"
#include "meshfix_vol_map/bent_bar.h"
#include "meshfix_vol_map/biharmonic_weights.h"
#include "meshfix_vol_map/check_volume_mesh.h"
#include "meshfix_vol_map/heat_geodesic.h"
#include "meshfix_vol_map/map_to_input.h"
#include "meshfix_vol_map/positive_winding_number_mesh.h"
#include "meshfix_vol_map/tet_mesh_io.h"
#include "meshfix_vol_map/tetrahedralize_surface.h"
#include "rt_resample/cli.h"

using namespace meshfix_vol_map;

namespace {

// "V[,V...]": vertex indices (checked against the mesh once it is read).
std::vector<int> vertex_list(const std::string& text) {
  std::vector<int> out;
  std::size_t b = 0;
  for (;;) {
    const std::size_t e = text.find(',', b);
    out.push_back(static_cast<int>(
        rt_resample::cli::parse_integer(text.substr(b, e == std::string::npos ? std::string::npos : e - b), 0,
                                        std::numeric_limits<int>::max())));
    if (e == std::string::npos) return out;
    b = e + 1;
  }
}

bool write_off(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, std::string& error) {
  std::string s = "OFF\n" + std::to_string(V.rows()) + " " + std::to_string(F.rows()) + " 0\n";
  char b[96];
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    std::snprintf(b, sizeof b, "%.17g %.17g %.17g\n", V(i, 0), V(i, 1), V(i, 2));
    s += b;
  }
  for (Eigen::Index i = 0; i < F.rows(); ++i)
    s += "3 " + std::to_string(F(i, 0)) + " " + std::to_string(F(i, 1)) + " " + std::to_string(F(i, 2)) + "\n";
  try {
    rt_resample::cli::write_file_atomically(path, s);  // temporary file + rename: never a partial file
  } catch (const std::exception& e) {
    return error = e.what(), false;
  }
  return true;
}

int demo(const std::string& dir) {
  ::mkdir(dir.c_str(), 0777);
  const double radius = 3, width = 1, angle = 2 * M_PI + 0.5, length = radius * angle;
  const BarSurface bar = make_bar_surface(length, width, 100, 4);
  const Eigen::MatrixXd V0 = bend_bar(bar.P, radius, 0.35), U0 = bend_bar(bar.P, radius, 1.6);
  Eigen::MatrixXd TU, GV;
  Eigen::MatrixXi TT, GT;
  std::string error;
  if (!tetrahedralize_surface(U0, bar.F, "pq1.5Y", TU, TT, error)) {
    std::fprintf(stderr, "meshfix-vol-apps: %s\n", error.c_str());
    return 1;
  }
  MapToInputOptions opt;
  opt.progress = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
  const MapToInputResult r = map_to_input(TU, TT, V0, bar.F, opt);
  if (!r.valid) {
    std::fprintf(stderr, "meshfix-vol-apps: %s\n", r.message.c_str());
    return 1;
  }
  const VolumeMeshCheck check = check_volume_mesh(r.TV, r.T, V0, bar.F);
  std::vector<int> to_glued;
  if (!positive_winding_number_mesh(V0, bar.F, GV, GT, to_glued, error)) {
    std::fprintf(stderr, "meshfix-vol-apps: %s\n", error.c_str());
    return 1;
  }
  std::vector<int> ha, hb, ga, gb;
  for (Eigen::Index i = 0; i < bar.P.rows(); ++i) {
    if (bar.P(i, 0) == 0) ha.push_back(static_cast<int>(i)), ga.push_back(to_glued[i]);
    if (bar.P(i, 0) == length) hb.push_back(static_cast<int>(i)), gb.push_back(to_glued[i]);
  }
  const int a = bar.cap_start_center, b = bar.cap_end_center;
  const Eigen::VectorXd d = heat_geodesic(r.TV, r.T, {a});
  const Eigen::VectorXd g = heat_geodesic(GV, GT, {to_glued[a]});
  const Eigen::MatrixXd W = biharmonic_weights(r.TV, r.T, {ha, hb});
  const Eigen::MatrixXd GW = biharmonic_weights(GV, GT, {ga, gb});
  if (d.size() == 0 || g.size() == 0 || W.size() == 0 || GW.size() == 0) {
    std::fprintf(stderr, "meshfix-vol-apps: a linear solve failed\n");
    return 1;
  }
  PointFields fo{{"geodesic_distance", d}, {"biharmonic_start", W.col(0)}, {"biharmonic_end", W.col(1)}};
  PointFields fg{{"geodesic_distance", g}, {"biharmonic_start", GW.col(0)}, {"biharmonic_end", GW.col(1)}};
  if (!write_tet_mesh(dir + "/omega.vtk", r.TV, r.T, error, fo) ||
      !write_tet_mesh(dir + "/glued.vtk", GV, GT, error, fg) ||
      !write_tet_mesh(dir + "/omega.mesh", r.TV, r.T, error) || !write_off(dir + "/bar.off", V0, bar.F, error)) {
    std::fprintf(stderr, "meshfix-vol-apps: %s\n", error.empty() ? "cannot write" : error.c_str());
    return 1;
  }
  const double ri = radius - width / 2;
  const double planar = 2 * std::sqrt(radius * radius - ri * ri) + ri * (angle - 2 * std::acos(ri / radius));
  const double rise = 0.35 * angle / (2 * M_PI);
  std::printf("{\n  \"input_faces\": %ld,\n  \"omega_seconds\": %.3f,\n  \"omega_tets\": %ld,\n"
              "  \"omega_valid\": %s,\n  \"omega_min_dihedral_deg\": %.3f,\n  \"glued_tets\": %ld,\n"
              "  \"ends_straight_distance\": %.4f,\n  \"ends_distance_along_bar\": %.4f,\n"
              "  \"ends_geodesic_omega\": %.4f,\n  \"ends_geodesic_glued\": %.4f,\n"
              "  \"files\": [\"%s/omega.vtk\", \"%s/glued.vtk\", \"%s/omega.mesh\", \"%s/bar.off\"]\n}\n",
              long(bar.F.rows()), r.seconds, long(r.T.rows()), check.valid ? "true" : "false",
              check.min_dihedral_deg, long(GT.rows()), (V0.row(a) - V0.row(b)).norm(),
              std::sqrt(planar * planar + rise * rise), d(b), g(to_glued[b]), dir.c_str(), dir.c_str(),
              dir.c_str(), dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mesh, out, demo_dir;
  bool overwrite = false;
  std::vector<int> sources;
  std::vector<std::vector<int>> handles;
  rt_resample::cli::Parser p("meshfix-vol-apps",
                             "meshfix-vol-apps MESH -o OUT.vtk [--geodesic-from V[,V...]] [--handle V[,V...]]...\n"
                             "meshfix-vol-apps --demo DIR",
                             "Applications of a consistently overlapping tet mesh (thesis 5.5), as VTK point fields.");
  p.positional("MESH", "tet mesh (.mesh, .msh, .vtk, .node), e.g. meshfix-vol's output",
               [&](const std::string& v) { mesh = v; })
      .text("-o", "OUT.vtk", "legacy VTK file with the mesh and the fields below", &out)
      .text("--geodesic-from", "VS", "field geodesic_distance: volumetric distance to vertices VS (heat method)",
            [&](const std::string& v) { sources = vertex_list(v); })
      .text("--handle", "VS",
            "one handle (repeat): fields biharmonic_<k>, the biharmonic weight that is 1 on handle k and 0 on "
            "the other handles (Dirichlet conditions, sparse solve)",
            [&](const std::string& v) { handles.push_back(vertex_list(v)); })
      .text("--demo", "DIR",
            "bent bar whose ends interpenetrate: maps it with meshfix-vol's map, builds the "
            "positive-winding-number mesh that glues the overlap, computes both fields on both and writes "
            "DIR/omega.vtk, DIR/glued.vtk, DIR/bar.off, DIR/omega.mesh; prints the distances between the ends "
            "as JSON",
            &demo_dir)
      .flag("--overwrite", rt_resample::cli::kOverwriteHelp, &overwrite)
      .epilog("Outputs are written through temporary files and renamed: never a partial file.\n"
              "Exit status: 0 done, 1 computation failed, 2 bad usage, unreadable input or an existing output.");
  if (auto rc = p.parse(argc, argv)) return *rc;
  if (!demo_dir.empty()) {
    if (!mesh.empty() || !out.empty() || !sources.empty() || !handles.empty())
      return p.usage_error("--demo takes no MESH, -o, --geodesic-from or --handle");
    try {
      rt_resample::cli::check_outputs({demo_dir + "/omega.vtk", demo_dir + "/glued.vtk", demo_dir + "/omega.mesh",
                                       demo_dir + "/bar.off"},
                                      {}, overwrite);
    } catch (const rt_resample::cli::UsageError& e) {
      return p.usage_error(e.what());
    }
    rt_resample::cli::install_interrupt_cleanup();
    return demo(demo_dir);
  }
  if (mesh.empty() || out.empty() || (sources.empty() && handles.empty()))
    return p.usage_error("need MESH, -o OUT.vtk and --geodesic-from or --handle");
  {
    // Never over the input (also through a link), existing outputs kept unless --overwrite.
    std::vector<std::string> outs{out}, ins{mesh};
    const size_t dot = out.find_last_of('.');
    if (dot != std::string::npos && out.compare(dot, std::string::npos, ".node") == 0)
      outs.push_back(out.substr(0, dot) + ".ele");
    const size_t mdot = mesh.find_last_of('.');
    if (mdot != std::string::npos && mesh.compare(mdot, std::string::npos, ".node") == 0)
      ins.push_back(mesh.substr(0, mdot) + ".ele");
    try {
      rt_resample::cli::check_outputs(outs, ins, overwrite);
    } catch (const rt_resample::cli::UsageError& e) {
      return p.usage_error(e.what());
    }
  }
  rt_resample::cli::install_interrupt_cleanup();
  Eigen::MatrixXd TV;
  Eigen::MatrixXi T;
  std::string error;
  if (!read_tet_mesh(mesh, TV, T, error)) {
    std::fprintf(stderr, "meshfix-vol-apps: %s\n", error.c_str());
    return 2;
  }
  for (const auto& list : handles)
    for (int v : list)
      if (v >= TV.rows()) {
        std::fprintf(stderr, "meshfix-vol-apps: vertex %d out of range (%ld vertices)\n", v, long(TV.rows()));
        return 2;
      }
  for (int v : sources)
    if (v >= TV.rows()) {
      std::fprintf(stderr, "meshfix-vol-apps: vertex %d out of range (%ld vertices)\n", v, long(TV.rows()));
      return 2;
    }
  PointFields fields;
  if (!sources.empty()) {
    const Eigen::VectorXd d = heat_geodesic(TV, T, sources);
    if (d.size() == 0) {
      std::fprintf(stderr, "meshfix-vol-apps: the heat method failed (degenerate mesh?)\n");
      return 1;
    }
    fields["geodesic_distance"] = d;
  }
  if (!handles.empty()) {
    const Eigen::MatrixXd W = biharmonic_weights(TV, T, handles);
    if (W.size() == 0) {
      std::fprintf(stderr, "meshfix-vol-apps: biharmonic weights failed (overlapping handles or degenerate mesh)\n");
      return 1;
    }
    for (Eigen::Index k = 0; k < W.cols(); ++k) fields["biharmonic_" + std::to_string(k)] = W.col(k);
  }
  if (!write_tet_mesh(out, TV, T, error, fields)) {
    std::fprintf(stderr, "meshfix-vol-apps: %s\n", error.c_str());
    return 1;
  }
  std::fprintf(stderr, "meshfix-vol-apps: wrote %s (%ld vertices, %ld tets)\n", out.c_str(), long(TV.rows()), long(T.rows()));
  return 0;
}
