// Validity checks for meshfix-vol's input surface (thesis §5.3–5.4: a closed, orientable,
// outward oriented triangle mesh, possibly self-intersecting, without negative winding regions).
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshfix_vol/winding_survey.h"

namespace meshfix_vol {

// Thrown by check_input; what() says which rule the input breaks, where, and what to do.
struct InvalidInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct InputReport {
  int vertices = 0;
  int faces = 0;
  int edges = 0;
  int components = 0;
  std::vector<int> genus;             // per connected component
  std::vector<double> signed_volume;  // per component (= integral of its winding number)
  // Winding numbers a hair off the surface (winding_probes.h: both sides of every face and the
  // sectors around every intersection segment, so every region the surface bounds is seen).
  int min_winding = 0;                // smallest (0 unless the input has negative regions)
  int max_winding = 0;                // largest (2 or more where parts overlap)
  int negative_winding_faces = 0;     // faces next to a region of negative winding number
  Eigen::Vector3d min_winding_point = Eigen::Vector3d::Zero();  // a probe where min_winding is
  std::vector<Fold> folds;            // the negative regions, grouped (winding_survey.h)
};

// The negative-winding rejection: what() lists every fold; folds and the report for callers that
// offer to repair them (the pipeline's message says what --repair would do).
struct NegativeWindingInput : InvalidInput {
  NegativeWindingInput(const std::string& what, InputReport r) : InvalidInput(what), report(std::move(r)) {}
  InputReport report;
};

// "fold 1: winding -1 at (x, y, z), faces 3, 7, vertices 1, 2, 5; fold 2: ..." (at most
// max_folds folds and max_items faces or vertices each, then "... (N more)").
std::string describe_folds(const std::vector<Fold>& folds, int max_folds = 10, int max_items = 12);

// Checks (V, F) and throws InvalidInput on the first violated rule:
// finite coordinates; indices in range; every vertex used; no face repeating a vertex; no
// zero-area face (exact collinearity); no duplicate face (same three vertices in any order);
// every edge shared by exactly two faces (closed, edge-manifold); each vertex's faces form one
// fan (vertex-manifold); neighbours traverse their common edge in opposite directions
// (consistently oriented); no region of negative winding number (inward oriented components, or
// a side pulled through another as in thesis Fig. 5.16: such a shape has no well-defined
// interior; NegativeWindingInput, listing every fold). Returns the statistics above on success.
// allow_negative_winding: count the faces bounding negative regions (report field) instead of
// rejecting; for inputs whose tiny local fold-overs are known and accepted.
InputReport check_input(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, bool allow_negative_winding = false);

}  // namespace meshfix_vol
