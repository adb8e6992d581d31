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

#include "src/batch_main.h"
#include "meshfix_vol/mesh_io.h"
#include "meshfix_vol/pipeline.h"
#include "meshfix_vol/write_tet_mesh.h"
#include "meshfix_vol_map/check_volume_mesh.h"
#include "meshfix_vol_map/map_to_input.h"
#include "meshfix_vol_map/omega_budget_hint.h"
#include "meshfix_vol_map/run_check.h"
#include "rt_resample/atomic_output.h"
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
  // A line that is never dropped nor overwritten (Ω's path choice, a failed path, a refinement):
  // its own line, on a terminal and in a log alike.
  void note(const std::string& stage, const std::string& text) {
    if (!enabled_) return;
    std::fprintf(stderr, "%s[%-7s] %s\n", tty_ ? "\r\033[K" : "", stage.c_str(), text.c_str());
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
  for (int i = 1; i < argc; ++i)  // --batch IN_DIR -o OUT_DIR: src/batch_main.cpp
    if (std::strcmp(argv[i], "--batch") == 0 || std::strncmp(argv[i], "--batch=", 8) == 0) return batch_main(argc, argv);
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
  bool binary = false, quiet = false, overwrite = false, no_advance = false, no_components_apart = false;
  long long max_elements = kDefaultMaxElements;
  cli::Parser p("meshfix-vol",
                "meshfix-vol IN -o OUT [--report R.json] [--keep-intermediate DIR]\n"
                "            [--stop-after surface|tets] [options]\n"
                "meshfix-vol --check OUT --against IN\n"
                "meshfix-vol --batch IN_DIR -o OUT_DIR [--jobs N] [--format mesh|msh|vtk|node] [options] (see --batch --help)",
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
      .flag("--repair",
            "repair the input first (off by default: the boundary is then exactly IN): weld duplicate vertices, "
            "drop degenerate and duplicate faces, fill holes up to --max-hole-edges, unfold folds of negative "
            "winding number and smooth faces turned over their neighbours, moving vertices at most "
            "--max-repair-displacement; the repaired surface is written to <OUT stem>.repaired.off and is the "
            "output's boundary",
            &opt.repair)
      .number("--max-repair-displacement", "X", "--repair: largest vertex move unfolding a fold or smoothing a flap, in mean edge lengths",
              &opt.repair_options.unfold.max_displacement, Range::above(0))
      .integer("--max-hole-edges", "N", "--repair: largest hole filled, in boundary edges", &opt.repair_options.max_hole_edges,
               3, 100000000)
      .number("--weld-tolerance", "X", "--repair: vertices closer than X mean edge lengths are welded",
              &opt.repair_options.weld_tolerance, Range::at_least(0))
      .flag("--no-advance",
            "start the map from the reverse flow's U_0, as the thesis does (by default from U_0 moved towards "
            "IN away from its intersections as far as it stays intersection-free: the advance stage)",
            &no_advance)
      .flag("--no-components-apart",
            "flow the whole surface even when its components intersect only each other (by default each "
            "component is then tetrahedralized on its own, without the flows: winding numbers add over "
            "components)",
            &no_components_apart)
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
      .flag("--overwrite",
            std::string(cli::kOverwriteHelp) +
                ". Outputs: OUT, OUT.invalid.<ext>, the report, the intermediate files; a stale "
                "OUT.invalid.<ext> is removed when a valid OUT is written, and the reverse",
            &overwrite)
      .flag("-q,--quiet", "no progress bar", &quiet)
      .epilog("exit status: 0 success, 1 invalid input or failure (no valid map: OUT.invalid.<ext>), 2 usage error.");
  if (auto rc = p.parse(argc, argv)) return *rc;
  opt.advance = !no_advance;
  opt.components_apart = !no_components_apart;
  if (in.empty()) return usage_error("no input file");
  if (out.empty()) return usage_error("no output file (-o OUT)");
  const bool omega = stop_after.empty();
  const std::string oext = file_extension(out);
  const bool surface_ext = oext == "obj" || oext == "off" || oext == "ply" || oext == "stl";
  const bool tet_ext = oext == "mesh" || oext == "msh" || oext == "vtk" || oext == "node" || oext == "ele";
  if (stop_after == "surface" && !surface_ext) return usage_error("--stop-after surface writes .obj, .off, .ply or .stl");
  if (stop_after == "tets" && !tet_ext) return usage_error("--stop-after tets writes .mesh, .msh, .vtk, .node or .ele");
  if (omega && !tet_ext) return usage_error("the tet mesh output is .mesh, .msh, .vtk, .node or .ele");
  // Every file this run may write: OUT (and its .node/.ele/.face siblings), the best attempt
  // OUT.invalid.<ext>, the report, the --keep-intermediate files.
  const std::string invalid_out = meshfix_vol_map::invalid_output_path(out);
  const std::vector<std::string> out_files = written_files(out);
  const std::vector<std::string> invalid_files = omega ? written_files(invalid_out) : std::vector<std::string>{};
  std::vector<std::string> outputs = out_files;
  outputs.insert(outputs.end(), invalid_files.begin(), invalid_files.end());
  if (!report_path.empty()) outputs.push_back(report_path);
  // --repair: the repaired surface beside OUT, <OUT stem>.repaired.off (the output's boundary).
  const std::string repaired_out =
      opt.repair ? out.substr(0, out.size() - oext.size() - 1) + ".repaired.off" : std::string();
  if (opt.repair) outputs.push_back(repaired_out);
  std::vector<std::string> intermediates;
  if (!opt.keep_intermediate.empty()) {
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(opt.keep_intermediate, ec)) {
      const std::string name = e.path().filename().string();
      if (name == "u0.obj" || name == "vtstar.obj" ||
          (name.rfind("phi_", 0) == 0 && name.size() > 8 && name.compare(name.size() - 4, 4, ".obj") == 0))
        intermediates.push_back(e.path().string());
    }
  }
  // Never overwrite the input (also not through a sibling, the report, the best attempt or an
  // intermediate file); existing outputs are kept unless --overwrite (rt_resample/atomic_output.h).
  std::vector<std::string> all_outputs = outputs;
  all_outputs.insert(all_outputs.end(), intermediates.begin(), intermediates.end());
  try {
    cli::check_outputs(all_outputs, {in}, overwrite);
  } catch (const cli::UsageError& e) {
    return usage_error(e.what());
  }
  try {
    for (const std::string& o : outputs) cli::check_output_folder(o);  // now, not after the run
  } catch (const cli::OutputError& e) {
    std::fprintf(stderr, "meshfix-vol: %s\n", e.what());
    return 1;
  }
  cli::install_interrupt_cleanup();
  if (overwrite)  // a rerun may write fewer phi_NNNN.obj: none of an earlier run's is kept
    for (const std::string& o : intermediates) std::remove(o.c_str());

  if (opt.repair)
    opt.repair_log = [](const std::string& line) { std::fprintf(stderr, "repair %s\n", line.c_str()); };
  PipelineState state;
  PipelineReport& r = state.report;
  ProgressBar bar(!quiet);
  Pipeline pipeline = Pipeline::standard(opt, omega ? "tets" : stop_after);
  // Ω and its independent check: the map is accepted only when both say valid.
  meshfix_vol_map::MapToInputResult map;
  meshfix_vol_map::VolumeMeshCheck verdict;
  bool omega_ran = false;
  if (omega)
    pipeline.add({"omega", [&](PipelineState& s, const ProgressFn& progress) {
                    meshfix_vol_map::MapToInputOptions mo = map_opt;
                    // The check stage has measured V_0's winding exactly; the map repeats it
                    // only to refuse an input let through by --allow-negative-winding.
                    mo.check_negative_winding = s.report.input.min_winding < 0;
                    mo.progress = [&](const std::string& line) {
                      if (line.rfind("Ω: step", 0) != 0) bar.note("omega", line);  // events: every one shown
                      else if (progress) progress("omega", homotopy_fraction(line), line);
                    };
                    map = meshfix_vol_map::map_to_input(s.TV, s.TT, s.V0, s.F, mo);
                    omega_ran = true;
                    s.report.omega_seconds = map.seconds;
                    verdict = meshfix_vol_map::check_volume_mesh(map.TV, map.T, s.V0, s.F);
                    s.report.tets = static_cast<int>(map.T.rows());
                    s.report.tet_vertices = static_cast<int>(map.TV.rows());
                    s.report.flipped = static_cast<int>(verdict.inverted());
                    s.report.min_dihedral_deg = verdict.min_dihedral_deg;
                    s.report.max_boundary_deviation = verdict.max_boundary_deviation;
                  }});
  int rc = 0;
  bool read_ok = false;
  try {
    read_mesh(in, state.V0, state.F, max_elements);
    r.faces = static_cast<int>(state.F.rows());  // also in the report of an input the check rejects
    read_ok = true;
    pipeline.run(
        state,
        [&](const std::string& s, double f, const std::string& n) {
          if (!(s == "omega" && omega_ran && !(map.valid && verdict.valid))) bar.update(s, f, n);  // no 100 % on failure
        },
        [&](const std::string& s, double sec) { bar.done(s, sec); });
    r.status = omega ? "valid" : "written";
  } catch (const MeshIoError& e) {
    r.status = "unreadable";
    r.message = e.what();
    std::fprintf(stderr, "meshfix-vol: %s\n", e.what());
    rc = 1;
  } catch (const InvalidInput& e) {
    r.status = "invalid_input";
    r.message = e.what();
    std::fprintf(stderr, "\nmeshfix-vol: invalid input %s: %s\n", in.c_str(), e.what());
    rc = 1;
  } catch (const std::exception& e) {
    r.status = "failed";
    r.message = e.what();
    std::fprintf(stderr, "\nmeshfix-vol: %s\n", e.what());
    rc = 1;
  }
  // Stage outcomes: the completed ones are in stage_seconds, the next one (if any) failed.
  const size_t completed = r.stage_seconds.size();
  for (size_t i = 0; i < pipeline.stages().size(); ++i) {
    const std::string& name = pipeline.stages()[i].name;
    std::string outcome = i < completed ? "ok" : (i == completed && read_ok && rc != 0) ? "failed" : "not run";
    if (outcome == "failed") r.failed_stage = name;
    r.stage_outcomes.emplace_back(name, outcome);
  }
  if (!read_ok) r.failed_stage = "read";
  const bool map_failed = rc == 0 && omega && !(map.valid && verdict.valid);
  std::string why;
  if (map_failed) {
    why = map.message;
    if (why.empty()) {  // the map claimed success, the independent check disagrees
      why = "the validator rejected the map";
      for (const std::string& e : verdict.errors) why += "; " + e;
    }
    r.status = "no_valid_map";
    r.failed_stage = "omega";
    r.message = "no valid volumetric map: " + why;
    r.stage_outcomes.back().second = "no valid map";
    rc = 1;
  }
  if (omega_ran) {
    std::string j = "{\"valid\": " + std::string(map.valid ? "true" : "false") +
                    ", \"validator_valid\": " + (verdict.valid ? "true" : "false") +
                    ", \"path\": " + (map.path.empty() ? "null" : json_text(map.path)) +
                    ", \"steps\": " + std::to_string(map.steps) +
                    ", \"slim_iterations\": " + std::to_string(map.slim_iterations) +
                    ", \"refinements\": " + std::to_string(map.refinements) +
                    ", \"s_reached\": " + std::to_string(map.reached) +
                    ", \"inverted\": " + std::to_string(map.inverted) +
                    ", \"crumpled_vertices\": " + std::to_string(map.crumpled_vertices.size()) +
                    ", \"seconds\": " + std::to_string(map.seconds) +
                    ", \"reason\": " + json_text(map_failed ? why : map.message) + "}";
    r.omega_json = j;
  }

  // Outputs: each file to a temporary file beside it, then all renamed into place together at
  // the end, so a failed write, a failed report or an interrupt leaves none of them behind.
  using cli::commit_temp, cli::make_temp_path, cli::remove_all_temps, cli::remove_temp, cli::track_temp,
      cli::write_file_atomically;
  std::vector<std::pair<std::string, std::string>> pending;  // temporary -> final
  std::vector<std::string> produced;                          // the final paths of this run
  auto stage_tet = [&](const std::string& final_path, const Eigen::MatrixXd& TV, const Eigen::MatrixXi& TT) {
    const std::string tmp = make_temp_path(final_path);
    const std::vector<std::string> tmps = written_files(tmp), finals = written_files(final_path);
    for (const std::string& t : tmps)
      if (t != tmp) track_temp(t);  // the .ele/.face siblings of a temporary .node
    write_tet_mesh(tmp, TV, TT, state.F);
    for (size_t k = 0; k < tmps.size(); ++k) pending.emplace_back(tmps[k], finals[k]);
  };
  std::string best_attempt;
  try {
    if (opt.repair && !state.repair.steps.empty()) {  // the repair stage completed (a refusal keeps none)
      const std::string tmp = make_temp_path(repaired_out);
      write_mesh(tmp, state.V0, state.F);
      pending.emplace_back(tmp, repaired_out);
    }
    if (rc == 0 && stop_after == "surface") {
      const std::string tmp = make_temp_path(out);
      write_mesh(tmp, state.U0, state.F, binary);
      pending.emplace_back(tmp, out);
    } else if (rc == 0 && stop_after == "tets") {
      stage_tet(out, state.TV, state.TT);
    } else if (rc == 0 && omega) {
      stage_tet(out, map.TV, map.T);
    } else if (map_failed && map.T.rows() > 0) {
      stage_tet(invalid_out, map.TV, map.T);
      best_attempt = invalid_out;
    }
    for (const auto& [t, f] : pending) r.written.push_back(f);
    if (!report_path.empty()) {
      const std::string tmp = make_temp_path(report_path);
      pending.emplace_back(tmp, report_path);
      write_file_atomically(tmp, report_json(r), report_path);
    }
    for (const auto& [t, f] : pending) {
      commit_temp(t, f);
      produced.push_back(f);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshfix-vol: %s; nothing written\n", e.what());
    for (const auto& [t, f] : pending) remove_temp(t);
    for (const std::string& f : produced) std::remove(f.c_str());
    remove_all_temps();
    return 1;
  }
  // With --overwrite, what an earlier run left at OUT, OUT.invalid.<ext> or R and this run did
  // not produce is removed: a valid OUT never stands beside a stale best attempt, nor the reverse.
  if (overwrite)
    for (const std::string& o : outputs)
      if (std::find(produced.begin(), produced.end(), o) == produced.end()) std::remove(o.c_str());
  if (rc != 0 && !map_failed) return rc;

  if (r.components_flowed > 0)
    std::fprintf(stderr, "%d of %d components intersect themselves and went through the flows; the other %d, "
                 "tetrahedralized on their own, stayed at the input\n",
                 r.components_flowed, r.components_flowed + r.components_meshed_apart, r.components_meshed_apart);
  else if (r.components_meshed_apart > 0)
    std::fprintf(stderr, "the %d components intersect only each other: no flow, each tetrahedralized on its own\n",
                 r.components_meshed_apart);
  std::fprintf(stderr,
               "%d faces, %d intersecting pairs; flow: %d steps (phi %.3f s, %.0f pairs/s detection), "
               "psi %.3f s (%d contact re-solves)\n"
               "area |log ratio| median/p99: U_0 %.4f/%.4f, V_t* %.4f/%.4f; Hausdorff to input: U_0 %.4g, "
               "V_t* %.4g (bbox diagonal %.4g)\n",
               r.faces, r.intersecting_pairs, r.flow_steps, r.phi_seconds, r.pairs_per_second, r.psi_seconds,
               r.contact_rounds, r.area_log_ratio_median, r.area_log_ratio_p99, r.vtstar_area_log_ratio_median,
               r.vtstar_area_log_ratio_p99, r.hausdorff_u0, r.hausdorff_vtstar, r.bbox_diagonal);
  if (stop_after == "tets") std::fprintf(stderr, "%d tets, %d vertices, %d flipped\n", r.tets, r.tet_vertices, r.flipped);
  if (omega)
    std::fprintf(stderr,
                 "omega %.3f s (%s path, %d steps, %d SLIM iterations, %d refinements): %d tets, %d vertices, "
                 "%d inverted (exact), min dihedral %.3g deg (%.3g before vertex smoothing), max boundary "
                 "deviation %.3g\n",
                 map.seconds, map.path.empty() ? "no" : map.path.c_str(), map.steps, map.slim_iterations, map.refinements, r.tets,
                 r.tet_vertices, r.flipped, verdict.min_dihedral_deg,
                 map.valid ? map.min_dihedral_before_deg : verdict.min_dihedral_deg, verdict.max_boundary_deviation);
  if (map_failed) {
    std::fprintf(stderr, "meshfix-vol: no valid volumetric map: %s\n", why.c_str());
    // With --allow-negative-winding the failure is certain, not a matter of budget (the map says
    // why: no tet mesh with positive tets has a boundary enclosing negative winding).
    const bool impossible = r.input.min_winding < 0;
    if (!best_attempt.empty())
      std::fprintf(stderr, "meshfix-vol: best attempt written to %s (not to %s)\n", best_attempt.c_str(), out.c_str());
    // Whether more time would help: only when Ω was still progressing at its budget.
    const std::string hint = impossible ? std::string() : meshfix_vol_map::omega_budget_hint(map, map_opt.max_seconds);
    if (!hint.empty()) std::fprintf(stderr, "meshfix-vol: %s\n", hint.c_str());
  }
  return rc;
}
