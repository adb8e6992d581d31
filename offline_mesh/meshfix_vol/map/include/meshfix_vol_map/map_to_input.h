// Ω: the locally injective volumetric map of the tet mesh of U_0 onto the input surface V_0
// (thesis eq. 5.7-5.9).
//
// Method (a homotopy with hard injectivity, instead of Schüller et al. 2013's quadratic boundary
// penalty, which is what failed on the thesis's Dog): the boundary moves along the straight path
// B(s) = U_0 + s (V_0 - U_0), s: 0 -> 1, and it is part of every step. One step is an iteration of
// SLIM (Rabinovich et al. 2017) on the symmetric Dirichlet energy Σ vol (|J|² + |J⁻¹|²), J the
// Jacobian from U_0 (the rest state) to the current state, with the boundary prescribed at
// B(s_target): the step direction moves boundary and interior together, and the step length is
// cut to 80% of the largest one that keeps every tet positive (roots of det(J(t)) = 0, a cubic per
// tet), so no state on the way has an inverted tet and the energy barrier keeps them away from
// flat. The boundary reaches s only as far as that step allows; between boundary steps a few SLIM
// iterations with the boundary held relax the interior. When progress stalls, the worst tets are
// refined (their longest interior edge split at its midpoint in rest and current space, which
// keeps both positive). The last boundary step lands on V_0 exactly (a copy, not arithmetic), and
// the result is accepted only when every tet is positive by CGAL's exact orientation.
//
// Before the homotopy, V_0 is refused where no map can exist: a region of negative winding
// number, or a crumpled vertex (its link, the ring of its faces seen from it on the unit sphere,
// crosses itself: a curve with an odd number of double points bounds no immersed disk, so no
// positive tets can fill the umbrella's inner side).
//
// Before the homotopy, split_boundary_only_elements() removes tets whose four vertices all lie on
// the surface (their volume would be fixed at V_0) while still in U_0 space.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace meshfix_vol_map {

enum class BoundaryPathKind {
  automatic,       // rotation-aware first, the straight path with the time left if that fails
  rotation_aware,  // only the rotation-aware path (boundary_path.h)
  straight,        // only U_0 + s (V_0 - U_0)
};

struct MapToInputOptions {
  BoundaryPathKind path = BoundaryPathKind::automatic;
  double max_seconds = 600;       // wall-clock budget for the whole map
  int max_steps = 5000;           // boundary steps (each followed by relaxation)
  int relax_iterations = 4;       // SLIM iterations with the boundary held, per boundary step
  int polish_iterations = 30;     // at most this many more at V_0 (stop when the energy settles)
  int max_refinements = 30;       // stall-triggered refinement rounds
  double refine_fraction = 0.02;  // fraction of tets (the worst) refined per round
  // After a valid map: move interior vertices to raise the smallest dihedral angles
  // (improve_dihedral_angles.h; every tet stays positive, exact). 0 sweeps: off.
  int dihedral_sweeps = 8;
  // Refuse at once when V_0 encloses a region of negative winding number (no map exists there);
  // a caller that has already checked V_0 exactly (meshfix-vol's check stage) may skip it.
  bool check_negative_winding = true;
  // Refuse at once when V0 has crumpled vertices (meshfix_vol/crumpled_vertices.h: a vertex whose
  // own faces overlap, which no locally injective map keeps; none of the 133 corpus models that
  // map has one, docs/meshfix_vol_corpus.md run 7).
  bool check_crumpled_vertices = true;
  double dihedral_target_deg = 20;  // tets below this angle have their free vertices moved
  // Progress lines ("Ω: s=0.42 ..."), at most about one per second; null = silent.
  std::function<void(const std::string&)> progress;
};

struct MapToInputResult {
  // The map: vertices 0..n-1 are V_0 (bit-identical when valid), then the interior vertices;
  // T positive by exact orientation when valid. When not valid: the best attempt, with the
  // boundary set to V_0 (so its inverted tets show where the map failed).
  Eigen::MatrixXd TV;
  Eigen::MatrixXi T;
  bool valid = false;
  std::string message;        // why it failed (empty when valid)
  long long inverted = 0;     // tets of (TV, T) not strictly positive, exact
  double reached = 0;         // homotopy parameter s reached (1 = boundary at V_0)
  int steps = 0, slim_iterations = 0, refinements = 0;
  long long boundary_only_tets = 0, split_edges = 0, split_faces = 0, refined_edges = 0;
  double seconds = 0;
  // When (seconds since the start of Ω) the reported attempt last raised s by at least 1e-3, or
  // started: tells a budget that ran out while s was still rising from a stall (omega_budget_hint).
  double last_advance_seconds = 0;
  // Boundary path of the reported attempt: "rotation-aware", "straight", or "direct" (the tets with
  // the boundary placed at V_0 were already positive by exact orientation: taken at once, s = 1).
  std::string path;
  double energy = 0;          // symmetric Dirichlet energy / total rest volume (6 = isometry)
  // Smallest dihedral angle of the valid map before and after improve_dihedral_angles, degrees,
  // and how many vertex moves that took (0 when it is off or the map is not valid).
  double min_dihedral_before_deg = 0, min_dihedral_deg = 0;
  long long dihedral_moves = 0;
  // V_0's crumpled vertices when the map was refused for them (check_crumpled_vertices).
  std::vector<int> crumpled_vertices;
};

// U: #U x 3 tet mesh vertices in U_0 space (rows 0..n-1 the surface vertices, in input order),
// T: #T x 4 positive tets, V0: n x 3 input positions, F: the input triangles (boundary faces of
// T, outward). Never throws on bad geometry; a malformed call (sizes, indices, a non-positive
// tet in U, a boundary face that is no input triangle) returns valid = false with the reason.
MapToInputResult map_to_input(const Eigen::MatrixXd& U, const Eigen::MatrixXi& T,
                              const Eigen::MatrixXd& V0, const Eigen::MatrixXi& F,
                              const MapToInputOptions& options = {});

// "out.mesh" -> "out.invalid.mesh": where a tool writes a best attempt that is not valid.
std::string invalid_output_path(const std::string& out_path);

}  // namespace meshfix_vol_map
