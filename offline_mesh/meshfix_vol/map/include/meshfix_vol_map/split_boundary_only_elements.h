// Gives every tet touching the boundary room to move, in U_0 space, before the map to V_0.
//
// TetGen without boundary Steiner points ("Y") makes tets whose four vertices are all surface
// vertices. At V_0's fixed positions such a tet's volume is fixed and may be negative, and
// splitting only its interior does not help: the signed volumes of any subdivision of a tet with
// fixed corners sum to the tet's. What helps is splitting what is fixed and interior: every
// interior edge joining two surface vertices is split at its midpoint, then every interior face
// whose three vertices are surface vertices (after the edge splits its edges are surface edges) is
// split at its centroid. Afterwards every tet and every interior face has a free vertex, except
// a component that is a lone tet of four input triangles.
//
// Inputs: U (#U x 3) and T (#T x 4, positive) with vertices 0..n-1 the surface vertices, F the
// surface triangles. Outputs: U, T extended in place (new vertices appended after the existing
// ones, tets replaced by their pieces). Pieces are verified by exact orientation in U; pieces that
// rounding made non-positive (only possible for near-flat input tets) are counted in
// `nonpositive_pieces` so the caller can refuse to go on.
#pragma once

#include <Eigen/Core>

namespace meshfix_vol_map {

struct BoundarySplitStats {
  long long boundary_only_tets_before = 0;  // tets with four surface vertices, before
  long long split_edges = 0, split_faces = 0, nonpositive_pieces = 0;
  long long boundary_only_tets_after = 0;
};

BoundarySplitStats split_boundary_only_elements(Eigen::MatrixXd& U, Eigen::MatrixXi& T, int n,
                                                const Eigen::MatrixXi& F);

}  // namespace meshfix_vol_map
