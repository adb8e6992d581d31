// meshfix-vol as a pipeline of named stages over one shared state, with a report.
// Stages: [repair (--repair)] -> check -> phi (forward cMCF) -> psi (reverse flow) -> measure ->
// tets (TetGen). A surface whose components intersect only each other skips the flow and is
// meshed component by component (tetrahedralize_components.h).
// The volumetric map Ω lives in meshfix_vol_map (which does not depend on this library); the
// meshfix-vol tool adds it as one more stage "omega" after "tets" that fills
// report.omega_seconds, tets, tet_vertices, flipped, min_dihedral_deg and max_boundary_deviation.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "meshfix_vol/check_input.h"
#include "meshfix_vol/cmcf_flow.h"
#include "meshfix_vol/repair_surface.h"
#include "meshfix_vol/reverse_flow.h"
#include "meshfix_vol/self_intersections.h"
#include "meshfix_vol/tetrahedralize.h"

namespace meshfix_vol {

struct PipelineOptions {
  CmcfOptions cmcf;
  ReverseFlowOptions reverse;  // reverse.margin is overwritten from margin_edge_fraction
  TetrahedralizeOptions tets;
  // Separation margin of U_0 as a fraction of the input's mean edge length: touching faces are
  // exactly intersection-free but fail TetGen's floating-point checks.
  double margin_edge_fraction = 0.005;
  bool allow_negative_winding = false;  // see check_input()
  std::string keep_intermediate;  // directory for V_t (every flow state), V_t*, U_0; "" = none
  // Opt-in repair before the check (repair_surface.h): the state's V0, F become the repaired
  // surface, the boundary of everything after it. Without it, a fold rejection says what the
  // repair would do (a dry run of unfold_folds with repair_options.unfold).
  bool repair = false;
  RepairOptions repair_options;
  // Start the map from U_0 moved towards the input away from its intersections while it stays
  // intersection-free (advance_towards_input.h); false: from Ψ's U_0 as the thesis does.
  bool advance = true;
  // Mesh a surface whose components intersect only each other component by component, without
  // the flows (tetrahedralize_components.h); false: the whole surface goes through Φ and Ψ.
  bool components_apart = true;
  std::function<void(const std::string&)> repair_log;  // one line per repair step, when set
};

// Statistics of one run; JSON keys in report_json().
struct PipelineReport {
  InputReport input;
  int faces = 0;
  int intersecting_pairs = 0;  // of the input (CGAL self_intersections pairs)
  int flow_steps = 0;          // t* / δ
  double phi_seconds = 0, psi_seconds = 0;
  std::optional<double> omega_seconds;  // null unless the omega stage ran
  double detect_seconds = 0;            // all self-intersection queries in Φ
  long long detect_calls = 0;
  double pairs_per_second = 0;          // intersecting pairs reported per second of detection in Φ
  int tets = 0, tet_vertices = 0;
  // per-face |log(area / area of V_0)| of U_0 and of V_t* (both in the unit-area frame)
  double area_log_ratio_median = 0, area_log_ratio_p99 = 0;
  double vtstar_area_log_ratio_median = 0, vtstar_area_log_ratio_p99 = 0;
  double hausdorff_u0 = 0, hausdorff_vtstar = 0;  // to V_0, input units
  double bbox_diagonal = 0;                       // of V_0, input units
  int flipped = 0;                                // non-positive tets of the output
  // of the output of the omega stage (null unless it ran): smallest dihedral angle in degrees,
  // largest |TV_i - V0_i| over the input vertices (0 when the boundary is exact)
  std::optional<double> min_dihedral_deg, max_boundary_deviation;
  int contact_rounds = 0, max_fixed_vertices = 0, near_pairs_u0 = 0, relaxation_steps = 0;
  long long arap_iterations = 0;
  int registrations_dropped = 0;
  // Components meshed one by one (tetrahedralize_components.h), 0 when the surface went whole;
  // components that went through the flows as a surface of their own beside them (the partly
  // case), 0 otherwise.
  int components_meshed_apart = 0, components_flowed = 0;
  double margin = 0, min_separation_u0 = 0;       // input units
  // The advance stage (advance_towards_input.h): the map starts from B(s) = U_0 + s W (V_0 - U_0),
  // the surfaces it tested, and the Hausdorff distance of that start to V_0 (input units).
  double advance_s = 0, hausdorff_start = 0;
  int advance_tests = 0;
  std::vector<std::pair<std::string, double>> stage_seconds;
  // The run's outcome, filled by the tool (meshfix-vol writes a report for every run):
  // status "valid" | "written" (--stop-after) | "no_valid_map" | "invalid_input" | "unreadable" |
  // "failed"; the stage that failed or rejected (empty when none), the message, each stage's
  // outcome in order ("ok", "failed", "no valid map", "not run"), the files written, and the Ω
  // stage's details as a ready JSON object (path, steps, refinements, s reached, reason ...).
  std::string status, failed_stage, message;
  std::vector<std::pair<std::string, std::string>> stage_outcomes;
  std::vector<std::string> written;
  std::string omega_json;  // "" = null
  std::string repair_json;  // repair_report_json() of the repair stage, "" = null (no --repair)
};

struct PipelineState {
  Eigen::MatrixXd V0;  // input, input units (after the repair stage: the repaired surface)
  Eigen::MatrixXi F;
  Eigen::MatrixXd V_input;  // the input as read, kept by the repair stage
  Eigen::MatrixXi F_input;
  RepairReport repair;      // filled by the repair stage
  Normalization normalization;
  std::unique_ptr<SelfIntersections> detector;
  std::vector<std::pair<int, int>> input_pairs;  // V0's intersecting pairs (the phi stage)
  CmcfResult flow;
  bool components_apart = false;  // the phi stage found components_apart(): no flow, tets per component
  // components_apart().partly: the self-intersecting components go through check .. advance as a
  // surface of their own, `part` (its vertex i is row part_vertices[i] of V0); the other components
  // stay at V0. Null otherwise.
  std::unique_ptr<PipelineState> part;
  std::vector<int> part_vertices;
  std::vector<int> tet_groups;  // face -> its TetGen call (tetrahedralize_groups); empty: one call
  ReverseFlowResult reverse;
  Eigen::MatrixXd U0;  // reverse flow result, input units; after the advance stage, the map's start
  Eigen::MatrixXd TV;  // tet mesh of U0: rows 0..#V0-1 are U0
  Eigen::MatrixXi TT;
  PipelineReport report;
};

// Progress of long stages: fraction in [0, 1] and a short note ("step 12, 340 pairs").
using ProgressFn = std::function<void(const std::string& stage, double fraction, const std::string& note)>;

struct Stage {
  std::string name;
  std::function<void(PipelineState&, const ProgressFn&)> run;
};

class Pipeline {
 public:
  // The stages up to and including `last` ("surface" = through psi/measure, "tets").
  static Pipeline standard(const PipelineOptions& options, const std::string& last);
  void add(Stage stage) { stages_.push_back(std::move(stage)); }
  const std::vector<Stage>& stages() const { return stages_; }
  // Runs every stage in order; stage_done(name, seconds) after each one. Exceptions propagate
  // (InvalidInput, TetGenError, std::runtime_error) with the stage's state left as it was.
  void run(PipelineState& state, const ProgressFn& progress,
           const std::function<void(const std::string&, double)>& stage_done = {}) const;

 private:
  std::vector<Stage> stages_;
};

// The report as a JSON object (keys: faces, intersecting_pairs, phi_seconds, psi_seconds,
// omega_seconds, tets, area_log_ratio_median, area_log_ratio_p99, hausdorff_u0,
// hausdorff_vtstar, flipped, then the extra statistics, min_dihedral_deg, max_boundary_deviation
// and stage_seconds).
std::string report_json(const PipelineReport& report);
// What --repair would do about the folds of (V, F), for the rejection message: "--repair would
// unfold 2 folds, moving 7 vertices by at most 0.3 mean edge lengths", or why it would refuse.
std::string repair_preview(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const UnfoldOptions& options);
// A quoted JSON string (escapes; invalid UTF-8 replaced by U+FFFD).
std::string json_text(const std::string& text);

// Median and 99th percentile of |log(A / A0)| per face.
std::pair<double, double> area_log_ratio_stats(const Eigen::MatrixXd& V, const Eigen::MatrixXd& V0,
                                               const Eigen::MatrixXi& F);

}  // namespace meshfix_vol
