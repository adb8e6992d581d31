#include <Eigen/Dense>
#include "meshfix_vol/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "meshfix_vol/advance_towards_input.h"
#include "meshfix_vol/massmatrix.h"
#include "meshfix_vol/mean_edge_length.h"
#include "meshfix_vol/mesh_io.h"
#include "meshfix_vol/reorient_components.h"
#include "meshfix_vol/tetrahedralize_components.h"
#include "meshfix_vol/winding_number.h"

namespace meshfix_vol {
namespace {

using Clock = std::chrono::steady_clock;

std::string intermediate_path(const PipelineOptions& o, const std::string& name) {
  return (std::filesystem::path(o.keep_intermediate) / name).string();
}

}  // namespace

std::pair<double, double> area_log_ratio_stats(const Eigen::MatrixXd& V, const Eigen::MatrixXd& V0,
                                               const Eigen::MatrixXi& F) {
  const Eigen::VectorXd A = face_areas(V, F), A0 = face_areas(V0, F);
  std::vector<double> r(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double q = A[f] / A0[f];
    r[static_cast<size_t>(f)] = q > 0 ? std::abs(std::log(q)) : std::numeric_limits<double>::infinity();
  }
  std::sort(r.begin(), r.end());
  auto quantile = [&](double p) {
    const double x = p * static_cast<double>(r.size() - 1);
    const size_t i = static_cast<size_t>(std::floor(x));
    const size_t j = std::min(i + 1, r.size() - 1);
    return r[i] + (x - static_cast<double>(i)) * (r[j] - r[i]);
  };
  return {quantile(0.5), quantile(0.99)};
}

// What --repair would do about the negative regions the check found, without doing it: the
// unfolding itself costs as much as the repair (seconds to minutes on a large model: a full
// self-intersection query per increment), so the fold part is an estimate from the check's own
// survey. The orientation step is cheap (a winding query per vertex of the negative components)
// and is run: its faces are exact.
std::string repair_preview(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<Fold>& folds) {
  Eigen::MatrixXi RF;
  const RepairStepReport turned = reorient_components(V, F, RF);
  const double h = mean_edge_length(V, F);
  std::ostringstream s;
  s.precision(3);
  s << "--repair would ";
  if (turned.count)
    s << "reorient " << turned.count << (turned.count == 1 ? " inside-out component" : " inside-out components")
      << " (" << turned.faces_flipped << " faces flipped)";
  // The folds left: those with a face the orientation step does not flip.
  int left = 0;
  size_t vertices = 0;
  std::ostringstream sizes;
  sizes.precision(3);
  for (const Fold& f : folds) {
    bool all_flipped = true;
    for (int g : f.faces) all_flipped = all_flipped && RF(g, 1) != F(g, 1);
    if (all_flipped) continue;
    Eigen::Vector3d lo = V.row(f.vertices[0]), hi = lo;
    for (int v : f.vertices) {
      lo = lo.cwiseMin(V.row(v).transpose());
      hi = hi.cwiseMax(V.row(v).transpose());
    }
    if (left < 10) sizes << (left ? ", " : "") << f.vertices.size() << " vertices " << (h > 0 ? (hi - lo).norm() / h : 0.0) << " mean edges across";
    ++left;
    vertices += f.vertices.size();
  }
  if (left) {
    s << (turned.count ? " and " : "") << "unfold " << left << (left == 1 ? " fold (" : " folds (") << sizes.str()
      << (left > 10 ? ", ..." : "") << "), moving about " << vertices
      << " vertices (an estimate from the winding survey, not a dry run: the vertices of the faces bounding the "
         "folds; the repair may grow rings around a fold, or refuse one that needs more than "
         "--max-repair-displacement)";
  }
  if (!turned.count && !left) s << "not change the orientation or unfold anything here";
  return s.str();
}

namespace {
// The options of the surface of self-intersecting components (PipelineState::part): no repair (the
// whole surface was repaired), no intermediate files (they would overwrite the whole's).
PipelineOptions part_options(PipelineOptions o) {
  o.repair = false;
  o.keep_intermediate.clear();
  o.repair_log = {};
  return o;
}
void run_stage(const PipelineOptions& options, const std::string& name, PipelineState& s, const ProgressFn& progress) {
  const Pipeline p = Pipeline::standard(part_options(options), "surface");
  for (const Stage& stage : p.stages())
    if (stage.name == name) return stage.run(s, progress);
  throw std::logic_error("pipeline: no stage " + name);
}
// The flow of a surface that does not flow (its U_0 is the input): its one state, V0n, counted
// intersection-free.
CmcfResult no_flow(const Eigen::MatrixXd& V0n) {
  CmcfResult r;
  r.states.push_back(V0n);
  r.pairs.push_back(0);
  r.intersection_free = true;
  return r;
}
// U_0 of the whole surface: V0, with the part's vertices at the part's U_0.
void lift_part(PipelineState& s) {
  s.U0 = s.V0;
  for (size_t i = 0; i < s.part_vertices.size(); ++i) s.U0.row(s.part_vertices[i]) = s.part->U0.row(static_cast<Eigen::Index>(i));
}
}  // namespace

Pipeline Pipeline::standard(const PipelineOptions& options, const std::string& last) {
  Pipeline p;
  if (options.repair)
    p.add({"repair", [options](PipelineState& s, const ProgressFn& progress) {
             s.V_input = s.V0;
             s.F_input = s.F;
             Eigen::MatrixXd RV;
             Eigen::MatrixXi RF;
             const double mean_edge = mean_edge_length(s.V_input, s.F_input);
             const double bbox = s.V0.rows() ? (s.V0.colwise().maxCoeff() - s.V0.colwise().minCoeff()).norm() : 0;
             RepairOptions ro = options.repair_options;
             if (progress) ro.unfold.progress = [&](double f, const std::string& note) { progress("repair", f, note); };
             // The steps done so far, for the report of a refused repair.
             RepairReport partial;
             partial.mean_edge = mean_edge;
             partial.bbox_diagonal = bbox;
             partial.input_vertices = static_cast<int>(s.V_input.rows());
             partial.input_faces = static_cast<int>(s.F_input.rows());
             try {
               s.repair = repair_surface(s.V_input, s.F_input, ro, RV, RF, [&](const RepairStepReport& step) {
                 partial.steps.push_back(step);
                 if (options.repair_log) options.repair_log(repair_step_summary(step, mean_edge, bbox));
               });
             } catch (const InvalidInput& e) {
               partial.refused = e.what();
               s.report.repair_json = repair_report_json(partial);
               throw;
             }
             s.report.repair_json = repair_report_json(s.repair);
             if (s.repair.changed) {
               s.V0 = std::move(RV);
               s.F = std::move(RF);
             }
           }});
  p.add({"check", [options](PipelineState& s, const ProgressFn&) {
           try {
             s.report.input = check_input(s.V0, s.F, options.allow_negative_winding);
           } catch (const NegativeWindingInput& e) {
             if (options.repair) throw;
             throw InvalidInput(std::string(e.what()) + ". " + repair_preview(s.V0, s.F, e.report.folds));
           } catch (const InvalidInput& e) {
             const std::string what = e.what();
             const bool repairable = what.find("not closed") != std::string::npos || what.find("repeats a vertex") != std::string::npos ||
                                     what.find("zero area") != std::string::npos || what.find("duplicates face") != std::string::npos ||
                                     what.find("used by no face") != std::string::npos;
             if (options.repair || !repairable) throw;
             throw InvalidInput(what + " (--repair welds duplicate vertices, drops degenerate and duplicate faces and fills small holes)");
           }
           s.report.faces = static_cast<int>(s.F.rows());
           s.report.bbox_diagonal = (s.V0.colwise().maxCoeff() - s.V0.colwise().minCoeff()).norm();
           s.normalization = unit_area_normalization(s.V0, s.F);
           s.detector = std::make_unique<SelfIntersections>(s.F);
         }});
  p.add({"phi", [options](PipelineState& s, const ProgressFn& progress) {
           const auto t0 = Clock::now();
           const Eigen::MatrixXd V0n = s.normalization.apply(s.V0);
           s.input_pairs = s.detector->intersecting_pairs(V0n);  // PMP's pairs
           s.report.intersecting_pairs = static_cast<int>(s.input_pairs.size());
           // Components that intersect only each other are meshed one by one, without a flow
           // (tetrahedralize_components.h): the input is then its own U_0.
           const ComponentsApart apart = components_apart(V0n, s.F, s.input_pairs);
           s.components_apart = apart.apart && options.components_apart;
           s.report.components_meshed_apart = s.components_apart ? apart.components : 0;
           if (s.components_apart) s.tet_groups = apart.component_of_face;
           if (apart.partly && options.components_apart) {
             // The self-intersecting components as a surface of their own; the others stay.
             auto part = std::make_unique<PipelineState>();
             std::vector<int> local(static_cast<size_t>(s.V0.rows()), -1), vertices, faces;
             for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
               if (!apart.self_intersecting[static_cast<size_t>(apart.component_of_face[static_cast<size_t>(f)])]) continue;
               faces.push_back(static_cast<int>(f));
               for (int k = 0; k < 3; ++k)
                 if (local[static_cast<size_t>(s.F(f, k))] < 0) {
                   local[static_cast<size_t>(s.F(f, k))] = static_cast<int>(vertices.size());
                   vertices.push_back(s.F(f, k));
                 }
             }
             part->V0.resize(static_cast<Eigen::Index>(vertices.size()), 3);
             for (size_t i = 0; i < vertices.size(); ++i) part->V0.row(static_cast<Eigen::Index>(i)) = s.V0.row(vertices[i]);
             part->F.resize(static_cast<Eigen::Index>(faces.size()), 3);
             for (size_t i = 0; i < faces.size(); ++i)
               for (int k = 0; k < 3; ++k) part->F(static_cast<Eigen::Index>(i), k) = local[static_cast<size_t>(s.F(faces[i], k))];
             bool checked = true;
             try {
               run_stage(options, "check", *part, progress);
             } catch (const InvalidInput&) {
               // Alone, the part is no valid input (say a negative region that another component's
               // positive one covered): the whole surface goes through the flows instead.
               checked = false;
             }
             if (checked) {
               const int flowing = static_cast<int>(
                   std::count(apart.self_intersecting.begin(), apart.self_intersecting.end(), char(1)));
               if (progress)
                 progress("phi", 0.0,
                          std::to_string(flowing) + " of " + std::to_string(apart.components) +
                              " components intersect themselves: they go through the flows, the other " +
                              std::to_string(apart.components - flowing) + " are meshed on their own");
               run_stage(options, "phi", *part, progress);
               s.part = std::move(part);
               s.part_vertices = std::move(vertices);
               // TetGen calls: the part's faces together, every other component on its own.
               std::vector<int> group_of_component(static_cast<size_t>(apart.components), 0);
               for (int c = 0, next = 1; c < apart.components; ++c)
                 if (!apart.self_intersecting[static_cast<size_t>(c)]) group_of_component[static_cast<size_t>(c)] = next++;
               s.tet_groups.resize(static_cast<size_t>(s.F.rows()));
               for (Eigen::Index f = 0; f < s.F.rows(); ++f)
                 s.tet_groups[static_cast<size_t>(f)] = group_of_component[static_cast<size_t>(apart.component_of_face[static_cast<size_t>(f)])];
               s.report.components_meshed_apart = apart.components - flowing;
               s.report.components_flowed = flowing;
               const PipelineReport& pr = s.part->report;
               s.report.flow_steps = pr.flow_steps;
               s.report.detect_seconds = pr.detect_seconds;
               s.report.detect_calls = pr.detect_calls;
               s.report.pairs_per_second = pr.pairs_per_second;
               s.flow = no_flow(V0n);
               s.report.phi_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
               return;
             }
           }
           if (s.components_apart) {
             s.flow = no_flow(V0n);
             if (progress)
               progress("phi", 1.0,
                        "no flow: the " + std::to_string(apart.components) + " components intersect only each other (" +
                            std::to_string(apart.cross_pairs) + " pairs): each is meshed on its own");
             s.report.phi_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
             return;
           }
           int first_pairs = -1, last_counted = 0;
           s.flow = cmcf_flow(V0n, s.F, *s.detector, options.cmcf, [&](int k, int pairs) {
             if (first_pairs < 0) first_pairs = pairs;
             if (pairs >= 0) last_counted = pairs;
             const double frac = first_pairs > 0 ? 1.0 - static_cast<double>(last_counted) / first_pairs : 1.0;
             if (progress)
               progress("phi", std::clamp(frac, 0.0, 1.0),
                        "step " + std::to_string(k) + (pairs >= 0 ? ", " + std::to_string(pairs) + " intersecting pairs" : ", still intersecting"));
           });
           s.report.phi_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
           s.report.flow_steps = static_cast<int>(s.flow.states.size()) - 1;
           s.report.detect_seconds = s.flow.detect_seconds;
           s.report.detect_calls = static_cast<long long>(s.flow.states.size());
           s.report.pairs_per_second =
               s.flow.counted_seconds > 0 ? static_cast<double>(s.flow.detected_pairs) / s.flow.counted_seconds : 0;
           if (!s.flow.intersection_free) {
             // The last state is counted only when the flow counts it (-1: "some"); count it here.
             const long long left = s.flow.pairs.back() >= 0
                                        ? s.flow.pairs.back()
                                        : static_cast<long long>(s.detector->intersecting_pairs(s.flow.states.back()).size());
             throw std::runtime_error("cMCF did not remove all self-intersections within " +
                                      std::to_string(options.cmcf.max_steps) + " steps (" + std::to_string(left) +
                                      " pairs remain); shapes of genus > 0 need not become intersection-free (thesis §5.5.1)");
           }
           if (!options.keep_intermediate.empty()) {
             std::filesystem::create_directories(options.keep_intermediate);
             for (size_t k = 0; k < s.flow.states.size(); ++k) {
               char name[64];
               std::snprintf(name, sizeof name, "phi_%04zu.obj", k);
               write_mesh(intermediate_path(options, name), s.normalization.invert(s.flow.states[k]), s.F);
             }
             write_mesh(intermediate_path(options, "vtstar.obj"), s.normalization.invert(s.flow.states.back()), s.F);
           }
         }});
  p.add({"psi", [options](PipelineState& s, const ProgressFn& progress) {
           const auto t0 = Clock::now();
           ReverseFlowOptions ro = options.reverse;
           ro.margin = options.margin_edge_fraction * mean_edge_length(s.flow.states.front(), s.F);
           if (s.part) {
             run_stage(options, "psi", *s.part, progress);
             lift_part(s);
             s.reverse = ReverseFlowResult{};
             s.reverse.U0 = s.normalization.apply(s.U0);
             s.reverse.intersection_free = true;
             const PipelineReport& pr = s.part->report;
             s.report.contact_rounds = pr.contact_rounds;
             s.report.max_fixed_vertices = pr.max_fixed_vertices;
             s.report.relaxation_steps = pr.relaxation_steps;
             s.report.arap_iterations = pr.arap_iterations;
             s.report.registrations_dropped = pr.registrations_dropped;
             s.report.near_pairs_u0 = pr.near_pairs_u0;
             s.report.margin = pr.margin;
             s.report.min_separation_u0 = pr.min_separation_u0;
             s.report.psi_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
             return;
           }
           if (s.components_apart) {
             // Nothing to reverse: each component is intersection-free on its own, and the
             // components are meshed apart, so the input is U_0 (bit-exact).
             s.reverse = ReverseFlowResult{};
             s.reverse.U0 = s.flow.states.front();
             s.reverse.intersection_free = true;
             s.reverse.min_separation = ro.margin;
             s.U0 = s.V0;
             s.report.margin = ro.margin / s.normalization.scale;
             s.report.min_separation_u0 = s.report.margin;
             return;
           }
           s.reverse = reverse_flow(s.flow.states, s.F, *s.detector, ro, [&](int done, int total) {
             if (progress) progress("psi", total > 0 ? static_cast<double>(done) / total : 1.0, "step " + std::to_string(done) + "/" + std::to_string(total));
           });
           s.report.psi_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
           if (!s.reverse.intersection_free) throw std::logic_error("reverse flow ended with intersections");
           // Nothing to undo when the input was intersection-free: keep its coordinates bit-exact.
           s.U0 = s.flow.states.size() == 1 ? s.V0 : s.normalization.invert(s.reverse.U0);
           s.report.contact_rounds = s.reverse.contact_rounds;
           s.report.max_fixed_vertices = s.reverse.max_fixed_vertices;
           s.report.relaxation_steps = s.reverse.relaxation_steps;
           s.report.arap_iterations = s.reverse.iterations;
           s.report.registrations_dropped = s.reverse.registrations_dropped;
           s.report.near_pairs_u0 = s.reverse.near_pairs;
           s.report.margin = ro.margin / s.normalization.scale;
           s.report.min_separation_u0 = s.reverse.min_separation / s.normalization.scale;
           if (!options.keep_intermediate.empty()) {
             std::filesystem::create_directories(options.keep_intermediate);
             write_mesh(intermediate_path(options, "u0.obj"), s.U0, s.F);
           }
         }});
  p.add({"measure", [options](PipelineState& s, const ProgressFn&) {
           if (s.part) run_stage(options, "measure", *s.part, {});
           const Eigen::MatrixXd& V0n = s.flow.states.front();
           std::tie(s.report.area_log_ratio_median, s.report.area_log_ratio_p99) =
               area_log_ratio_stats(s.reverse.U0, V0n, s.F);
           std::tie(s.report.vtstar_area_log_ratio_median, s.report.vtstar_area_log_ratio_p99) =
               area_log_ratio_stats(s.flow.states.back(), V0n, s.F);
           s.report.hausdorff_u0 = hausdorff_distance(s.U0, s.F, s.V0, s.F);
           s.report.hausdorff_vtstar = hausdorff_distance(s.normalization.invert(s.flow.states.back()), s.F, s.V0, s.F);
           if (s.part) {  // V_t* is the part's (the other components do not flow)
             s.report.vtstar_area_log_ratio_median = s.part->report.vtstar_area_log_ratio_median;
             s.report.vtstar_area_log_ratio_p99 = s.part->report.vtstar_area_log_ratio_p99;
             s.report.hausdorff_vtstar = s.part->report.hausdorff_vtstar;
           }
         }});
  p.add({"advance", [options](PipelineState& s, const ProgressFn&) {
           if (s.part) {
             run_stage(options, "advance", *s.part, {});
             lift_part(s);
             s.report.advance_s = s.part->report.advance_s;
             s.report.advance_tests = s.part->report.advance_tests;
             s.report.hausdorff_start = hausdorff_distance(s.U0, s.F, s.V0, s.F);
             return;
           }
           // Nothing to advance when the input was intersection-free (U_0 is the input).
           s.report.advance_s = s.flow.states.size() == 1 ? 1 : 0;
           s.report.hausdorff_start = s.report.hausdorff_u0;
           if (!options.advance || s.flow.states.size() == 1) return;
           AdvanceOptions ao;
           ao.margin = options.margin_edge_fraction * mean_edge_length(s.V0, s.F);
           AdvanceResult a = advance_towards_input(s.U0, s.V0, s.F, *s.detector,
                                                   advance_weights(s.F, s.V0.rows(), s.input_pairs), ao);
           s.report.advance_s = a.s;
           s.report.advance_tests = a.tests;
           if (a.s > 0) {
             s.U0 = std::move(a.U);
             s.report.hausdorff_start = hausdorff_distance(s.U0, s.F, s.V0, s.F);
           }
           if (!options.keep_intermediate.empty()) {
             std::filesystem::create_directories(options.keep_intermediate);
             write_mesh(intermediate_path(options, "start.obj"), s.U0, s.F);
           }
         }});
  if (last == "surface") return p;
  p.add({"tets", [options](PipelineState& s, const ProgressFn&) {
           if (!s.tet_groups.empty()) tetrahedralize_groups(s.U0, s.F, s.tet_groups, options.tets, s.TV, s.TT);
           else tetrahedralize(s.U0, s.F, options.tets, s.TV, s.TT);
           s.report.tets = static_cast<int>(s.TT.rows());
           s.report.tet_vertices = static_cast<int>(s.TV.rows());
           s.report.flipped = check_tet_mesh(s.TV, s.TT, s.F).non_positive;
         }});
  return p;
}

void Pipeline::run(PipelineState& state, const ProgressFn& progress,
                   const std::function<void(const std::string&, double)>& stage_done) const {
  for (const Stage& stage : stages_) {
    const auto t0 = Clock::now();
    if (progress) progress(stage.name, 0.0, "");
    stage.run(state, progress);
    const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
    state.report.stage_seconds.emplace_back(stage.name, sec);
    if (progress) progress(stage.name, 1.0, "");
    if (stage_done) stage_done(stage.name, sec);
  }
}

std::string json_text(const std::string& in) {
  // Quoted JSON string; bytes that are not well-formed UTF-8 become U+FFFD (a path or message
  // may hold a file's raw bytes).
  std::string o = "\"";
  for (size_t i = 0; i < in.size();) {
    const unsigned char c = static_cast<unsigned char>(in[i]);
    size_t len = c < 0x80 ? 1 : (c >= 0xC2 && c <= 0xDF) ? 2 : (c >= 0xE0 && c <= 0xEF) ? 3
               : (c >= 0xF0 && c <= 0xF4) ? 4 : 0;
    bool ok = len > 0 && i + len <= in.size();
    for (size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(in[i + k]) & 0xC0) == 0x80;
    if (ok && len > 1) {
      const unsigned char d = static_cast<unsigned char>(in[i + 1]);
      ok = !((c == 0xE0 && d < 0xA0) || (c == 0xED && d > 0x9F) || (c == 0xF0 && d < 0x90) || (c == 0xF4 && d > 0x8F));
    }
    if (!ok) {
      o += "\xEF\xBF\xBD";
      ++i;
      continue;
    }
    if (c == '"' || c == '\\') {
      o += '\\';
      o += static_cast<char>(c);
    } else if (c < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o.append(in, i, len);
    }
    i += len;
  }
  return o + "\"";
}

std::string report_json(const PipelineReport& r) {
  std::ostringstream s;
  s.precision(10);
  auto num = [](double v) {
    if (!std::isfinite(v)) return std::string("null");
    char b[40];
    std::snprintf(b, sizeof b, "%.10g", v);
    return std::string(b);
  };
  s << "{\n";
  s << "  \"faces\": " << r.faces << ",\n";
  s << "  \"intersecting_pairs\": " << r.intersecting_pairs << ",\n";
  s << "  \"phi_seconds\": " << num(r.phi_seconds) << ",\n";
  s << "  \"psi_seconds\": " << num(r.psi_seconds) << ",\n";
  s << "  \"omega_seconds\": " << (r.omega_seconds ? num(*r.omega_seconds) : "null") << ",\n";
  s << "  \"tets\": " << r.tets << ",\n";
  s << "  \"area_log_ratio_median\": " << num(r.area_log_ratio_median) << ",\n";
  s << "  \"area_log_ratio_p99\": " << num(r.area_log_ratio_p99) << ",\n";
  s << "  \"hausdorff_u0\": " << num(r.hausdorff_u0) << ",\n";
  s << "  \"advance_s\": " << num(r.advance_s) << ",\n";
  s << "  \"advance_tests\": " << r.advance_tests << ",\n";
  s << "  \"hausdorff_start\": " << num(r.hausdorff_start) << ",\n";
  s << "  \"hausdorff_vtstar\": " << num(r.hausdorff_vtstar) << ",\n";
  s << "  \"flipped\": " << r.flipped << ",\n";
  s << "  \"vertices\": " << r.input.vertices << ",\n";
  s << "  \"components\": " << r.input.components << ",\n";
  s << "  \"components_meshed_apart\": " << r.components_meshed_apart << ",\n";
  s << "  \"components_flowed\": " << r.components_flowed << ",\n";
  s << "  \"negative_winding_faces\": " << r.input.negative_winding_faces << ",\n";
  s << "  \"genus\": [";
  for (size_t i = 0; i < r.input.genus.size(); ++i) s << (i ? ", " : "") << r.input.genus[i];
  s << "],\n";
  s << "  \"flow_steps\": " << r.flow_steps << ",\n";
  s << "  \"detect_seconds\": " << num(r.detect_seconds) << ",\n";
  s << "  \"detect_calls\": " << r.detect_calls << ",\n";
  s << "  \"pairs_per_second\": " << num(r.pairs_per_second) << ",\n";
  s << "  \"vtstar_area_log_ratio_median\": " << num(r.vtstar_area_log_ratio_median) << ",\n";
  s << "  \"vtstar_area_log_ratio_p99\": " << num(r.vtstar_area_log_ratio_p99) << ",\n";
  s << "  \"bbox_diagonal\": " << num(r.bbox_diagonal) << ",\n";
  s << "  \"tet_vertices\": " << r.tet_vertices << ",\n";
  s << "  \"contact_rounds\": " << r.contact_rounds << ",\n";
  s << "  \"max_fixed_vertices\": " << r.max_fixed_vertices << ",\n";
  s << "  \"relaxation_steps\": " << r.relaxation_steps << ",\n";
  s << "  \"arap_iterations\": " << r.arap_iterations << ",\n";
  s << "  \"registrations_dropped\": " << r.registrations_dropped << ",\n";
  s << "  \"margin\": " << num(r.margin) << ",\n";
  s << "  \"near_pairs_u0\": " << r.near_pairs_u0 << ",\n";
  s << "  \"min_separation_u0\": " << num(r.min_separation_u0) << ",\n";
  s << "  \"min_dihedral_deg\": " << (r.min_dihedral_deg ? num(*r.min_dihedral_deg) : "null") << ",\n";
  s << "  \"max_boundary_deviation\": " << (r.max_boundary_deviation ? num(*r.max_boundary_deviation) : "null")
    << ",\n";
  s << "  \"stage_seconds\": {";
  for (size_t i = 0; i < r.stage_seconds.size(); ++i)
    s << (i ? ", " : "") << "\"" << r.stage_seconds[i].first << "\": " << num(r.stage_seconds[i].second);
  s << "},\n";
  s << "  \"status\": " << json_text(r.status) << ",\n";
  s << "  \"failed_stage\": " << (r.failed_stage.empty() ? "null" : json_text(r.failed_stage)) << ",\n";
  s << "  \"message\": " << json_text(r.message) << ",\n";
  s << "  \"stages\": [";
  for (size_t i = 0; i < r.stage_outcomes.size(); ++i)
    s << (i ? ", " : "") << "{\"name\": " << json_text(r.stage_outcomes[i].first)
      << ", \"outcome\": " << json_text(r.stage_outcomes[i].second) << "}";
  s << "],\n";
  s << "  \"written\": [";
  for (size_t i = 0; i < r.written.size(); ++i) s << (i ? ", " : "") << json_text(r.written[i]);
  s << "],\n";
  s << "  \"omega\": " << (r.omega_json.empty() ? "null" : r.omega_json) << ",\n";
  s << "  \"repair\": " << (r.repair_json.empty() ? "null" : r.repair_json) << "\n}\n";
  return s.str();
}

}  // namespace meshfix_vol
