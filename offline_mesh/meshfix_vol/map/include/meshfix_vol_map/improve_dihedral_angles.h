// Raises the smallest dihedral angles of a positive tet mesh by moving its free vertices
// (optimization-based smoothing, after Freitag and Ollivier-Gooch 1997), keeping every tet
// positive by exact orientation and the fixed vertices bit-identical.
#pragma once

#include <Eigen/Core>

namespace meshfix_vol_map {

struct ImproveDihedralOptions {
  double target_deg = 20;  // vertices of tets whose smallest dihedral angle is below this move
  int sweeps = 8;          // passes over those vertices, then up to 4 x sweeps passes over the
                           // vertices of the tets near the current smallest angle (each phase
                           // ends early when nothing moves)
  double max_seconds = 30; // wall-clock budget
};

struct ImproveDihedralStats {
  double min_before_deg = 0, min_after_deg = 0;  // smallest dihedral angle of the mesh
  long long moves = 0;                           // accepted vertex moves
  int sweeps = 0;
  double seconds = 0;
};

// V: #V x 3 (rows 0..n_fixed-1 never change), T: #T x 4, every tet positive (det > 0) on entry.
// A free vertex of a tet below target_deg is moved to the best of a few candidates (towards the
// centroid of its neighbours, and along the direction that opens the worst angle of its star)
// only when the smallest dihedral angle of its star strictly grows and every tet of the star
// stays positive by exact orientation: the mesh's smallest angle never decreases and the mesh
// stays valid.
ImproveDihedralStats improve_dihedral_angles(Eigen::MatrixXd& V, const Eigen::MatrixXi& T, int n_fixed,
                                             const ImproveDihedralOptions& options = {});

// Smallest dihedral angle (degrees) of tet (a, b, c, d).
double tet_min_dihedral_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                            const Eigen::Vector3d& d);

}  // namespace meshfix_vol_map
