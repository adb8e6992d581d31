// meshfix-vol: tetrahedral mesh inside a self-intersecting triangle mesh (thesis ch. IV-V).
// Stages: input checks, forward cMCF flow Φ until intersection-free, reverse flow Ψ back to an
// intersection-free U_0 close to the input, TetGen inside U_0, and the locally injective
// volumetric map Ω of those tets back onto the input (meshfix_vol_map). The output is written
// only when the independent validator (check_volume_mesh) accepts it; otherwise the best attempt
// goes to OUT.invalid.<ext> and the exit status is 1. `meshfix-vol --check OUT --against IN` runs
// that validator on its own.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "meshfix_vol/mesh_io.h"
#include "meshfix_vol/pipeline.h"
#include "meshfix_vol/write_tet_mesh.h"
#include "meshfix_vol_map/check_volume_mesh.h"
#include "meshfix_vol_map/map_to_input.h"
#include "meshfix_vol_map/run_check.h"
#include "rt_resample/cli.h"

namespace {

const char kAbout[] =
    "Builds a tetrahedral mesh inside a self-intersecting closed triangle mesh IN (.obj .off .ply .stl),\n"
    "overlapping itself consistently with the surface (Sacht, thesis ch. V):\n"
    "  check  closed, edge- and vertex-manifold, consistently outward oriented, no degenerate or\n"
    "         duplicate faces, finite coordinates, no negative winding number region\n"
    "  phi    conformalized mean-curvature flow until the surface is intersection-free (V_t*)\n"
    "  psi    reverse flow (ARAP + safe contact) back to U_0, intersection-free, close to IN\n"
    "  tets   TetGen inside U_0: no boundary Steiner points, radius-edge bound\n"
    "  omega  locally injective map of the tets onto IN (homotopy + SLIM), checked independently:\n"
    "         boundary vertices bit-identical to IN's, every tet positive (exact), boundary = IN's faces";

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "meshfix-vol: %s (see --help)\n", msg.c_str());
  return 2;
}

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), tty_(isatty(STDERR_FILENO)) {}
  void update(const std::string& stage, double fraction, const std::string& note) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (stage == stage_ && fraction < 1.0 && now - last_ < std::chrono::milliseconds(tty_ ? 100 : 2000)) return;
    last_ = now;
    stage_ = stage;
    const int width = 30, filled = static_cast<int>(fraction * width + 0.5);
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(width, '-');
    std::fprintf(stderr, "%s[%-7s] %s %3.0f%% %-40s%s", tty_ ? "\r" : "", stage.c_str(), bar.c_str(),
                 100 * fraction, note.c_str(), tty_ ? "" : "\n");
    std::fflush(stderr);
  }
  void done(const std::string& stage, double seconds) {
    if (!enabled_) return;
    std::fprintf(stderr, "%s[%-7s] done in %.3f s%-50s\n", tty_ ? "\r" : "", stage.c_str(), seconds, "");
  }

 private:
  bool enabled_, tty_;
  std::string stage_;
  std::chrono::steady_clock::time_point last_{};
};

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::exists(b, ec) && std::filesystem::equivalent(a, b, ec);
}

// The files write_tet_mesh() / write_mesh() create for `path` (.node/.ele: three siblings).
std::vector<std::string> written_files(const std::string& path) {
  const std::string ext = meshfix_vol::file_extension(path);
  if (ext != "node" && ext != "ele") return {path};
  const std::string stem = path.substr(0, path.size() - ext.size() - 1);
  return {stem + ".node", stem + ".ele", stem + ".face"};
}

// Fraction for the progress bar from map_to_input's progress line ("Ω: step s=0.4200 ...").
double homotopy_fraction(const std::string& line) {
  const size_t at = line.find(" s=");
  if (at == std::string::npos) return 0;
  return std::clamp(std::atof(line.c_str() + at + 3), 0.0, 1.0);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace meshfix_vol;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--check" || a == "--against" || a.rfind("--check=", 0) == 0 || a.rfind("--against=", 0) == 0)
      return meshfix_vol_map::check_main(argc, argv);
  }
  namespace cli = rt_resample::cli;
  using cli::Range;
  meshfix_vol_map::MapToInputOptions map_opt;
  std::string in, out, report_path, stop_after;
  PipelineOptions opt;
  bool binary = false, quiet = false;
  long long max_elements = kDefaultMaxElements;
  cli::Parser p("meshfix-vol",
                "meshfix-vol IN -o OUT [--report R.json] [--keep-intermediate DIR]\n"
                "            [--stop-after surface|tets] [options]\n"
                "meshfix-vol --check OUT --against IN",
                kAbout);
  p.positional("IN", "", [&](const std::string& v) { in = v; })
      .text("-o", "OUT",
            "output: the tet mesh on IN as .mesh (Medit), .msh (Gmsh 2.2), .vtk (legacy VTK) or .node/.ele "
            "(TetGen: writes .node, .ele, .face), 17 significant digits. Vertices 0..n-1 are IN's, in IN's "
            "order, exactly; all tets positive. If no valid map is found, nothing is written to OUT: the best "
            "attempt goes to OUT.invalid.<ext> and the exit status is 1.\n"
            "--stop-after surface: U_0 as .obj/.off/.ply/.stl;\n--stop-after tets: the tet mesh of U_0 (same "
            "formats as above).",
            &out)
      .text("--stop-after", "STAGE", "surface | tets: stop before omega",
            [&](const std::string& v) {
              if (v != "surface" && v != "tets") throw std::invalid_argument("wants surface or tets, got '" + v + "'");
              stop_after = v;
            })
      .flag("--check", "(with --against IN) validate a tet mesh OUT against the input IN (independent of the "
            "pipeline): JSON verdict on stdout; exit 0 valid, 1 invalid, 2 unreadable", [] {})
      .text("--report", "R.json",
            "statistics (faces, intersecting_pairs, phi_seconds, psi_seconds, omega_seconds, tets, "
            "area_log_ratio_median/_p99, hausdorff_u0, hausdorff_vtstar, flipped, ..., min_dihedral_deg, "
            "max_boundary_deviation, stage_seconds)",
            &report_path)
      .text("--keep-intermediate", "DIR", "write every flow state phi_NNNN.obj, vtstar.obj and u0.obj",
            &opt.keep_intermediate)
      .flag("--binary", "binary PLY/STL surface output", &binary)
      .flag("--allow-negative-winding",
            "report faces bounding negative winding regions instead of rejecting (for inputs with known tiny "
            "fold-overs; such regions cannot be meshed)",
            &opt.allow_negative_winding)
      .number("--time-step", "X", "cMCF time step in unit-area units", &opt.cmcf.time_step, Range::above(0))
      .integer("--max-steps", "N", "give up the forward flow after N steps", &opt.cmcf.max_steps, 1, 100000000)
      .integer("--iterations", "N", "most local-global iterations per reverse solve", &opt.reverse.iterations, 1,
               100000000)
      .number("--tolerance", "X", "... until no vertex moves more than X mean edges", &opt.reverse.tolerance,
              Range::at_least(0))
      .number("--inertia", "X", "dynamics mass, fraction of the ARAP stiffness diagonal", &opt.reverse.inertia,
              Range::at_least(0))
      .integer("--relaxation-steps", "N", "extra reverse steps at t = 0", &opt.reverse.relaxation_steps, 0,
               100000000)
      .number("--repulsion", "W", "repulsion force weight", &opt.reverse.repulsion, Range::at_least(0))
      .number("--margin", "F", "separation margin of U_0, fraction of the mean edge length",
              &opt.margin_edge_fraction, Range::at_least(0))
      .text("--fixed-solve", "MODE", "refactor | schur: solving with fixed vertices",
            [&](const std::string& m) {
              if (m == "refactor") opt.reverse.fixed_solve = FixedSolve::kRefactor;
              else if (m == "schur") opt.reverse.fixed_solve = FixedSolve::kSchur;
              else throw std::invalid_argument("wants refactor or schur, got '" + m + "'");
            },
            "refactor")
      .number("--radius-edge", "Q", "TetGen quality bound", &opt.tets.radius_edge, Range::at_least(0))
      .text("--max-volume", "A", "TetGen -a: largest tet volume (0: no bound)",
            [&](const std::string& v) { opt.tets.max_volume = cli::parse_number(v, Range::at_least(0)); })
      .number("--omega-seconds", "S", "wall-clock budget of the omega stage", &map_opt.max_seconds, Range::above(0))
      .integer("--max-elements", "N",
               "largest number of vertices or triangles IN may have or declare (header counts are also "
               "checked against the file size before anything is read)",
               &max_elements, 1, kMaxElementsCap)
      .flag("-q,--quiet", "no progress bar", &quiet)
      .epilog("exit status: 0 success, 1 invalid input or failure (no valid map: OUT.invalid.<ext>), 2 usage error.");
  if (auto rc = p.parse(argc, argv)) return *rc;
  if (in.empty()) return usage_error("no input file");
  if (out.empty()) return usage_error("no output file (-o OUT)");
  const bool omega = stop_after.empty();
  const std::string oext = file_extension(out);
  const bool surface_ext = oext == "obj" || oext == "off" || oext == "ply" || oext == "stl";
  const bool tet_ext = oext == "mesh" || oext == "msh" || oext == "vtk" || oext == "node" || oext == "ele";
  if (stop_after == "surface" && !surface_ext) return usage_error("--stop-after surface writes .obj, .off, .ply or .stl");
  if (stop_after == "tets" && !tet_ext) return usage_error("--stop-after tets writes .mesh, .msh, .vtk, .node or .ele");
  if (omega && !tet_ext) return usage_error("the tet mesh output is .mesh, .msh, .vtk, .node or .ele");
  // Never overwrite the input (also not through the .node/.ele/.face siblings, the report or
  // the place a failed map's best attempt would go).
  const std::string invalid_out = meshfix_vol_map::invalid_output_path(out);
  std::vector<std::string> outputs = written_files(out);
  if (omega)
    for (const std::string& o : written_files(invalid_out)) outputs.push_back(o);
  if (!report_path.empty()) outputs.push_back(report_path);
  for (const std::string& o : outputs)
    if (same_file(in, o)) return usage_error("output " + o + " is the input file; refusing to overwrite it");

  PipelineState state;
  try {
    read_mesh(in, state.V0, state.F, max_elements);
  } catch (const MeshIoError& e) {
    std::fprintf(stderr, "meshfix-vol: %s\n", e.what());
    return 1;
  }
  ProgressBar bar(!quiet);
  Pipeline pipeline = Pipeline::standard(opt, omega ? "tets" : stop_after);
  // Ω and its independent check: the map is accepted only when both say valid.
  meshfix_vol_map::MapToInputResult map;
  meshfix_vol_map::VolumeMeshCheck verdict;
  if (omega)
    pipeline.add({"omega", [&](PipelineState& s, const ProgressFn& progress) {
                    meshfix_vol_map::MapToInputOptions mo = map_opt;
                    // The check stage has measured V_0's winding exactly; the map repeats it
                    // only to refuse an input let through by --allow-negative-winding.
                    mo.check_negative_winding = s.report.input.min_winding < 0;
                    mo.progress = [&](const std::string& line) {
                      if (progress) progress("omega", homotopy_fraction(line), line);
                    };
                    map = meshfix_vol_map::map_to_input(s.TV, s.TT, s.V0, s.F, mo);
                    s.report.omega_seconds = map.seconds;
                    verdict = meshfix_vol_map::check_volume_mesh(map.TV, map.T, s.V0, s.F);
                    s.report.tets = static_cast<int>(map.T.rows());
                    s.report.tet_vertices = static_cast<int>(map.TV.rows());
                    s.report.flipped = static_cast<int>(verdict.inverted());
                    s.report.min_dihedral_deg = verdict.min_dihedral_deg;
                    s.report.max_boundary_deviation = verdict.max_boundary_deviation;
                  }});
  std::string written;  // where a failed map's best attempt went ("" = nowhere)
  try {
    pipeline.run(
        state, [&](const std::string& s, double f, const std::string& n) { bar.update(s, f, n); },
        [&](const std::string& s, double sec) { bar.done(s, sec); });
    if (stop_after == "surface") {
      write_mesh(out, state.U0, state.F, binary);
    } else if (stop_after == "tets") {
      write_tet_mesh(out, state.TV, state.TT, state.F);
    } else if (map.valid && verdict.valid) {
      write_tet_mesh(out, map.TV, map.T, state.F);
    } else if (map.T.rows() > 0) {
      write_tet_mesh(invalid_out, map.TV, map.T, state.F);
      written = invalid_out;
    }
  } catch (const InvalidInput& e) {
    std::fprintf(stderr, "\nmeshfix-vol: invalid input %s: %s\n", in.c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nmeshfix-vol: %s\n", e.what());
    return 1;
  }
  const PipelineReport& r = state.report;
  std::fprintf(stderr,
               "%d faces, %d intersecting pairs; flow: %d steps (phi %.3f s, %.0f pairs/s detection), "
               "psi %.3f s (%d contact re-solves)\n"
               "area |log ratio| median/p99: U_0 %.4f/%.4f, V_t* %.4f/%.4f; Hausdorff to input: U_0 %.4g, "
               "V_t* %.4g (bbox diagonal %.4g)\n",
               r.faces, r.intersecting_pairs, r.flow_steps, r.phi_seconds, r.pairs_per_second, r.psi_seconds,
               r.contact_rounds, r.area_log_ratio_median, r.area_log_ratio_p99, r.vtstar_area_log_ratio_median,
               r.vtstar_area_log_ratio_p99, r.hausdorff_u0, r.hausdorff_vtstar, r.bbox_diagonal);
  if (stop_after == "tets") std::fprintf(stderr, "%d tets, %d vertices, %d flipped\n", r.tets, r.tet_vertices, r.flipped);
  const bool map_failed = omega && !(map.valid && verdict.valid);
  if (omega)
    std::fprintf(stderr,
                 "omega %.3f s (%s path, %d steps, %d SLIM iterations, %d refinements): %d tets, %d vertices, "
                 "%d inverted (exact), min dihedral %.3g deg (%.3g before vertex smoothing), max boundary "
                 "deviation %.3g\n",
                 map.seconds, map.path.empty() ? "no" : map.path.c_str(), map.steps, map.slim_iterations, map.refinements, r.tets,
                 r.tet_vertices, r.flipped, verdict.min_dihedral_deg,
                 map.valid ? map.min_dihedral_before_deg : verdict.min_dihedral_deg, verdict.max_boundary_deviation);
  if (map_failed) {
    std::string why = map.message;
    if (why.empty()) {  // the map claimed success, the independent check disagrees
      why = "the validator rejected the map";
      for (const std::string& e : verdict.errors) why += "; " + e;
    }
    std::fprintf(stderr, "meshfix-vol: no valid volumetric map: %s\n", why.c_str());
    // With --allow-negative-winding the failure is certain, not a matter of budget (the map says
    // why: no tet mesh with positive tets has a boundary enclosing negative winding).
    const bool impossible = r.input.min_winding < 0;
    if (!written.empty())
      std::fprintf(stderr, "meshfix-vol: best attempt written to %s (not to %s)%s\n", written.c_str(), out.c_str(),
                   impossible || map.message.find("budget") == std::string::npos
                       ? ""
                       : "; try a larger --omega-seconds");
  }
  if (!report_path.empty()) {
    std::ofstream rep(report_path);
    rep << report_json(r);
    if (!rep) {
      std::fprintf(stderr, "meshfix-vol: cannot write report %s\n", report_path.c_str());
      return 1;
    }
  }
  return map_failed ? 1 : 0;
}
