// meshfix-vol: tetrahedral mesh inside a self-intersecting triangle mesh (thesis ch. IV-V).
// Stages: input checks, forward cMCF flow Φ until intersection-free, reverse flow Ψ back to an
// intersection-free U_0 close to the input, TetGen inside U_0. The volumetric map Ω back onto the
// input is not implemented yet: without --stop-after the tool says so and exits 2.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "meshfix_vol/mesh_io.h"
#include "meshfix_vol/pipeline.h"
#include "meshfix_vol/write_tet_mesh.h"

namespace {

const char kHelp[] =
    "usage: meshfix-vol IN -o OUT [--report R.json] [--keep-intermediate DIR]\n"
    "                   [--stop-after surface|tets] [options]\n"
    "\n"
    "Builds a tetrahedral mesh inside a self-intersecting closed triangle mesh IN (.obj .off .ply .stl),\n"
    "overlapping itself consistently with the surface (Sacht, thesis ch. V):\n"
    "  check  closed, edge- and vertex-manifold, consistently outward oriented, no degenerate or\n"
    "         duplicate faces, finite coordinates, no negative winding number region\n"
    "  phi    conformalized mean-curvature flow until the surface is intersection-free (V_t*)\n"
    "  psi    reverse flow (ARAP + safe contact) back to U_0, intersection-free, close to IN\n"
    "  tets   TetGen inside U_0: no boundary Steiner points, radius-edge bound\n"
    "  omega  locally injective map of the tets onto IN: NOT IMPLEMENTED YET (exit 2)\n"
    "\n"
    "  -o OUT                   output; --stop-after surface: U_0 as .obj/.off/.ply/.stl;\n"
    "                           --stop-after tets: tet mesh of U_0 as .mesh (Medit), .msh (Gmsh 2.2),\n"
    "                           .vtk (legacy VTK) or .node/.ele (TetGen: writes .node, .ele, .face).\n"
    "                           Vertices 0..n-1 are IN's in IN's order; all tets positive.\n"
    "  --stop-after STAGE       surface | tets (required until omega exists)\n"
    "  --report R.json          statistics (faces, intersecting_pairs, phi_seconds, psi_seconds,\n"
    "                           omega_seconds, tets, area_log_ratio_median/_p99, hausdorff_u0,\n"
    "                           hausdorff_vtstar, flipped, ...)\n"
    "  --keep-intermediate DIR  write every flow state phi_NNNN.obj, vtstar.obj and u0.obj\n"
    "  --binary                 binary PLY/STL surface output\n"
    "  --allow-negative-winding report faces bounding negative winding regions instead of rejecting\n"
    "                           (for inputs with known tiny fold-overs; such regions cannot be meshed)\n"
    "  --time-step X            cMCF time step in unit-area units (default 1e-4)\n"
    "  --max-steps N            give up the forward flow after N steps (default 5000)\n"
    "  --iterations N           most local-global iterations per reverse solve (default 10)\n"
    "  --tolerance X            ... until no vertex moves more than X mean edges (default 1e-3)\n"
    "  --inertia X              dynamics mass, fraction of the ARAP stiffness diagonal (default 0.001)\n"
    "  --relaxation-steps N     extra reverse steps at t = 0 (default 10)\n"
    "  --repulsion W            repulsion force weight (default 1000)\n"
    "  --margin F               separation margin of U_0, fraction of the mean edge length (default 0.005)\n"
    "  --fixed-solve MODE       refactor | schur: solving with fixed vertices (default refactor)\n"
    "  --radius-edge Q          TetGen quality bound (default 2.0); --max-volume A: TetGen -a\n"
    "  -q, --quiet              no progress bar\n"
    "  -h, --help               this text\n"
    "\n"
    "exit status: 0 success, 1 invalid input or failure, 2 usage error or omega requested.\n";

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

}  // namespace

int main(int argc, char** argv) {
  using namespace meshfix_vol;
  std::string in, out, report_path, stop_after;
  PipelineOptions opt;
  bool binary = false, quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(name) + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "-h" || a == "--help") {
        std::fputs(kHelp, stdout);
        return 0;
      } else if (a == "-o") out = value("-o");
      else if (a == "--report") report_path = value("--report");
      else if (a == "--keep-intermediate") opt.keep_intermediate = value("--keep-intermediate");
      else if (a == "--stop-after") stop_after = value("--stop-after");
      else if (a == "--binary") binary = true;
      else if (a == "--allow-negative-winding") opt.allow_negative_winding = true;
      else if (a == "-q" || a == "--quiet") quiet = true;
      else if (a == "--time-step") opt.cmcf.time_step = std::stod(value("--time-step"));
      else if (a == "--max-steps") opt.cmcf.max_steps = std::stoi(value("--max-steps"));
      else if (a == "--iterations") opt.reverse.iterations = std::stoi(value("--iterations"));
      else if (a == "--tolerance") opt.reverse.tolerance = std::stod(value("--tolerance"));
      else if (a == "--inertia") opt.reverse.inertia = std::stod(value("--inertia"));
      else if (a == "--relaxation-steps") opt.reverse.relaxation_steps = std::stoi(value("--relaxation-steps"));
      else if (a == "--repulsion") opt.reverse.repulsion = std::stod(value("--repulsion"));
      else if (a == "--margin") opt.margin_edge_fraction = std::stod(value("--margin"));
      else if (a == "--radius-edge") opt.tets.radius_edge = std::stod(value("--radius-edge"));
      else if (a == "--max-volume") opt.tets.max_volume = std::stod(value("--max-volume"));
      else if (a == "--fixed-solve") {
        const std::string m = value("--fixed-solve");
        if (m == "refactor") opt.reverse.fixed_solve = FixedSolve::kRefactor;
        else if (m == "schur") opt.reverse.fixed_solve = FixedSolve::kSchur;
        else return usage_error("--fixed-solve must be refactor or schur");
      } else if (!a.empty() && a[0] == '-') return usage_error("unknown option " + a);
      else if (in.empty()) in = a;
      else return usage_error("more than one input file");
    } catch (const std::invalid_argument& e) {
      return usage_error(std::string("bad value: ") + e.what());
    } catch (const std::out_of_range&) {
      return usage_error("value out of range for " + a);
    }
  }
  if (in.empty()) return usage_error("no input file");
  if (out.empty()) return usage_error("no output file (-o OUT)");
  if (stop_after.empty())
    return usage_error("the volumetric map stage (omega: mapping the tets of U_0 back onto the input) is "
                       "not implemented yet, so no output on the input surface can be produced; use "
                       "--stop-after surface or --stop-after tets");
  if (stop_after != "surface" && stop_after != "tets") return usage_error("--stop-after must be surface or tets");
  if (opt.cmcf.time_step <= 0 || opt.cmcf.max_steps <= 0 || opt.reverse.iterations <= 0 ||
      opt.reverse.repulsion < 0 || opt.margin_edge_fraction < 0 || opt.tets.radius_edge < 0)
    return usage_error("numeric options must be positive");
  const std::string oext = file_extension(out);
  const bool surface_ext = oext == "obj" || oext == "off" || oext == "ply" || oext == "stl";
  const bool tet_ext = oext == "mesh" || oext == "msh" || oext == "vtk" || oext == "node" || oext == "ele";
  if (stop_after == "surface" && !surface_ext) return usage_error("--stop-after surface writes .obj, .off, .ply or .stl");
  if (stop_after == "tets" && !tet_ext) return usage_error("--stop-after tets writes .mesh, .msh, .vtk, .node or .ele");
  // Never overwrite the input (also not through the .node/.ele/.face siblings or the report).
  std::vector<std::string> outputs{out};
  if (oext == "node" || oext == "ele") {
    const std::string stem = out.substr(0, out.size() - oext.size() - 1);
    outputs = {stem + ".node", stem + ".ele", stem + ".face"};
  }
  if (!report_path.empty()) outputs.push_back(report_path);
  for (const std::string& o : outputs)
    if (same_file(in, o)) return usage_error("output " + o + " is the input file; refusing to overwrite it");

  PipelineState state;
  try {
    read_mesh(in, state.V0, state.F);
  } catch (const MeshIoError& e) {
    std::fprintf(stderr, "meshfix-vol: %s\n", e.what());
    return 1;
  }
  ProgressBar bar(!quiet);
  const Pipeline pipeline = Pipeline::standard(opt, stop_after);
  try {
    pipeline.run(
        state, [&](const std::string& s, double f, const std::string& n) { bar.update(s, f, n); },
        [&](const std::string& s, double sec) { bar.done(s, sec); });
    if (stop_after == "surface") {
      write_mesh(out, state.U0, state.F, binary);
    } else {
      write_tet_mesh(out, state.TV, state.TT, state.F);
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
  if (!report_path.empty()) {
    std::ofstream rep(report_path);
    rep << report_json(r);
    if (!rep) {
      std::fprintf(stderr, "meshfix-vol: cannot write report %s\n", report_path.c_str());
      return 1;
    }
  }
  return 0;
}
