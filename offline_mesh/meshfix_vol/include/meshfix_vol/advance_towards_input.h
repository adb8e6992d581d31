// The start of the volumetric map moved towards the input, away from its intersections, as far
// as the surface stays intersection-free (issue #16: Ω on real models; meshfix-vol's stage
// `advance`, off with --no-advance).
//
// Ψ ends at U_0, intersection-free, but on real models short of V_0 everywhere, also far from
// every intersection (camel of CGAL's data: 20 intersecting pairs, U_0 0.03 from V_0, bbox
// diagonal 1.7), and Ω then carries every boundary vertex that far while keeping U_0's tets
// positive: camel stalled at s = 0.58 for the whole budget. Any intersection-free surface with
// the input's connectivity can be tetrahedralized and mapped instead of U_0 (the map's degree,
// and so the output's overlap, depends on V_0 only). So the start is
//   B(s) = U_0 + s W (V_0 - U_0),
// W a per-vertex weight in [0, 1]: 1 far from the input's intersections, where V_0 itself is the
// best start, 0 next to them, where U_0 must keep the sheets apart (advance_weights), s the
// largest found by bisection for which B(s)
//   - is intersection-free (exactly, the flows' test),
//   - keeps non-adjacent faces at least min_separation_ratio of min(margin, U_0's smallest
//     separation) apart (touching faces are intersection-free but fail TetGen's floating-point
//     checks; Ψ keeps the same margin),
//   - keeps every triangle's area at least min_area_ratio of the smaller of its areas at U_0 and
//     V_0, its normal within 90 degrees of U_0's (TetGen meshes a surface no worse shaped than
//     the ends; the weights' slope or a far-turning face would otherwise collapse triangles).
// B(0) = U_0 qualifies; camel advances to s = 1 (the Hausdorff distance to V_0 0.030 -> 0.017,
// what is left being next to the intersections) and maps in 4.3 s. The ramp of W (4 to 16 hops)
// was chosen on the bull and the camel: 2 to 8 hops made the bull's Ω 27 steps and a refinement
// instead of 6 (11 s against 3.6 s, min dihedral 1.9 against 2.2 degrees), 6 to 24 the camel's 23
// steps instead of 6.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "meshfix_vol/self_intersections.h"

namespace meshfix_vol {

struct AdvanceOptions {
  int bisection_steps = 8;       // s to 1/256
  double min_area_ratio = 0.5;   // per triangle, against min(area at U_0, area at V_0)
  double margin = 0;             // separation of non-adjacent faces, input units (0: none)
  double min_separation_ratio = 0.5;  // of min(margin, U_0's smallest separation)
};

struct AdvanceResult {
  double s = 0;                  // B(s) is the new start
  int tests = 0;                 // surfaces tested
  Eigen::MatrixXd U;             // B(s)
};

// U0, V0: #V x 3 positions of the same mesh F (rows match); detector built for F; W: #V weights
// (empty: all 1, the straight path).
AdvanceResult advance_towards_input(const Eigen::MatrixXd& U0, const Eigen::MatrixXd& V0, const Eigen::MatrixXi& F,
                                    const SelfIntersections& detector, const Eigen::VectorXd& W,
                                    const AdvanceOptions& options = {});

// Per-vertex weights for the n vertices of F: 0 within `inner` edge hops of a vertex of a face in
// one of the input's intersecting pairs (SelfIntersections::intersecting_pairs of V0), rising
// linearly to 1 at `outer` hops and beyond (1 everywhere when none intersect).
Eigen::VectorXd advance_weights(const Eigen::MatrixXi& F, Eigen::Index n, const std::vector<std::pair<int, int>>& pairs,
                                int inner = 4, int outer = 16);

}  // namespace meshfix_vol
