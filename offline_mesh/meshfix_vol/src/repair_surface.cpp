#include "meshfix_vol/repair_surface.h"

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "meshfix_vol/check_input.h"
#include "meshfix_vol/fill_holes.h"
#include "meshfix_vol/mean_edge_length.h"
#include "meshfix_vol/orient_faces.h"
#include "meshfix_vol/pipeline.h"  // json_text
#include "meshfix_vol/remove_degenerate_faces.h"
#include "meshfix_vol/reorient_components.h"
#include "meshfix_vol/split_nonmanifold_vertices.h"
#include "meshfix_vol/weld_vertices.h"

namespace meshfix_vol {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

RepairReport repair_surface(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const RepairOptions& o,
                            Eigen::MatrixXd& RV, Eigen::MatrixXi& RF,
                            const std::function<void(const RepairStepReport&)>& step_done) {
  RepairReport r;
  r.input_vertices = static_cast<int>(V.rows());
  r.input_faces = static_cast<int>(F.rows());
  r.mean_edge = mean_edge_length(V, F);
  r.bbox_diagonal = V.rows() ? (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm() : 0;
  auto record = [&](const RepairStepReport& s) {
    r.steps.push_back(s);
    if (step_done) step_done(s);
  };
  Eigen::MatrixXd A, B;
  Eigen::MatrixXi FA, FB, FC;
  record(weld_vertices(V, F, o.weld_tolerance * r.mean_edge, A, FA));
  record(remove_degenerate_faces(A, FA, B, FB));
  // Hole filling needs every edge run both ways: faces flipped against their neighbours first.
  record(orient_faces(FB, FC));
  // A vertex where separate fans touch: closed fans get their own vertex before the hole filling
  // (CGAL cannot build such a vertex), every other fan after it (what the filling did not join).
  record(split_nonmanifold_vertices(B, FC, /*closed_fans_only=*/true, A, FA));
  record(fill_holes(A, FA, o.max_hole_edges, B, FB));
  record(split_nonmanifold_vertices(B, FB, /*closed_fans_only=*/false, A, FA));
  // An inside-out component is at winding -1 everywhere: flipped here, not moved as a fold.
  record(reorient_components(A, FA, RF));
  // The other rules first (the unfolding needs a closed manifold without degenerate faces), with
  // the winding survey that tells whether there is a fold at all.
  if (check_input(A, RF, /*allow_negative_winding=*/true).min_winding < 0) {
    record(unfold_folds(A, RF, o.unfold, B, &r.folds));
  } else {
    B = A;
    RepairStepReport none;
    none.name = "folds";
    none.note = "no fold";
    record(none);
  }
  // Faces turned over their neighbours: valid input, but Ω cannot fold them back (smooth_flaps.h).
  FlapOptions flaps = o.flaps;
  flaps.max_displacement = o.unfold.max_displacement;  // one bound: --max-repair-displacement
  record(smooth_flaps(B, RF, flaps, RV));
  r.vertices = static_cast<int>(RV.rows());
  r.faces = static_cast<int>(RF.rows());
  // Bit for bit: a step that had nothing to do hands its input on unchanged.
  r.changed = !(RV.rows() == V.rows() && RF.rows() == F.rows() && RF == F &&
                std::equal(RV.data(), RV.data() + RV.size(), V.data(),
                           [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }));
  return r;
}

std::string repair_step_summary(const RepairStepReport& s, double mean_edge, double bbox) {
  if (s.count == 0 &&
      s.vertices_moved + s.vertices_removed + s.vertices_added + s.faces_added + s.faces_removed + s.faces_flipped == 0)
    return s.name + ": nothing to do";
  char b[512];
  std::snprintf(b, sizeof b,
                "%s: %s; %d vertices moved, max %.3g / mean %.3g mean edges (%.3g / %.3g bbox diagonals), "
                "vertices +%d -%d, faces +%d -%d",
                s.name.c_str(), s.note.empty() ? "nothing to do" : s.note.c_str(), s.vertices_moved,
                mean_edge > 0 ? s.max_displacement / mean_edge : 0.0, mean_edge > 0 ? s.mean_displacement / mean_edge : 0.0,
                bbox > 0 ? s.max_displacement / bbox : 0.0, bbox > 0 ? s.mean_displacement / bbox : 0.0, s.vertices_added,
                s.vertices_removed, s.faces_added, s.faces_removed);
  return b;
}

std::string repair_report_json(const RepairReport& r) {
  auto rel = [](double x, double unit) { return unit > 0 ? num(x / unit) : "null"; };
  std::ostringstream s;
  s << "{\"changed\": " << (r.changed ? "true" : "false")
    << ", \"refused\": " << (r.refused.empty() ? std::string("null") : json_text(r.refused))
    << ", \"mean_edge\": " << num(r.mean_edge)
    << ", \"bbox_diagonal\": " << num(r.bbox_diagonal) << ", \"input_vertices\": " << r.input_vertices
    << ", \"input_faces\": " << r.input_faces << ", \"vertices\": " << r.vertices << ", \"faces\": " << r.faces
    << ",\n    \"steps\": [";
  for (size_t i = 0; i < r.steps.size(); ++i) {
    const RepairStepReport& t = r.steps[i];
    s << (i ? ",\n      " : "\n      ") << "{\"name\": \"" << t.name << "\", \"count\": " << t.count
      << ", \"vertices_moved\": " << t.vertices_moved << ", \"vertices_removed\": " << t.vertices_removed
      << ", \"vertices_added\": " << t.vertices_added << ", \"faces_removed\": " << t.faces_removed
      << ", \"faces_added\": " << t.faces_added << ", \"faces_flipped\": " << t.faces_flipped
      << ", \"max_displacement_mean_edges\": " << rel(t.max_displacement, r.mean_edge)
      << ", \"mean_displacement_mean_edges\": " << rel(t.mean_displacement, r.mean_edge)
      << ", \"max_displacement_bbox\": " << rel(t.max_displacement, r.bbox_diagonal)
      << ", \"mean_displacement_bbox\": " << rel(t.mean_displacement, r.bbox_diagonal) << ", \"note\": " << json_text(t.note)
      << "}";
  }
  s << "],\n    \"folds\": [";
  for (size_t i = 0; i < r.folds.size(); ++i) {
    const FoldRepair& f = r.folds[i];
    s << (i ? ",\n      " : "\n      ") << "{\"point\": [" << num(f.fold.point(0)) << ", " << num(f.fold.point(1)) << ", "
      << num(f.fold.point(2)) << "], \"winding\": " << f.fold.winding << ", \"faces\": [";
    for (size_t k = 0; k < f.fold.faces.size(); ++k) s << (k ? ", " : "") << f.fold.faces[k];
    s << "], \"vertices\": [";
    for (size_t k = 0; k < f.fold.vertices.size(); ++k) s << (k ? ", " : "") << f.fold.vertices[k];
    s << "], \"rings\": " << f.rings << ", \"vertices_moved\": " << f.vertices_moved
      << ", \"increments\": " << f.increments << ", \"clearing_increments\": " << f.clearing_increments
      << ", \"max_displacement_mean_edges\": " << rel(f.max_displacement, r.mean_edge)
      << ", \"extent_mean_edges\": " << rel(f.extent, r.mean_edge) << "}";
  }
  s << "]}";
  return s.str();
}

}  // namespace meshfix_vol
