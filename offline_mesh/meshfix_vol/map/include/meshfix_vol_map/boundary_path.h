// The path the boundary takes from U_0 to V_0 during Ω's homotopy.
//
// The straight path U_0 + s (V_0 - U_0) collapses parts that must turn by a large angle (a bar's
// end turning by 4 radians passes near the bend's centre, its triangles shrink to nothing and
// the tets on them cannot stay positive). The rotation-aware path interpolates each vertex's local
// deformation instead: the best affine map of its one-ring (plus its normal) from U_0 to V_0 is
// split into rotation and stretch (polar decomposition); each rotation is split into a twist about
// the dominant rotation axis, whose angle is unwrapped across the mesh (so a bar bent past a full
// turn turns by more than π where it must), and a small remaining rotation; both are interpolated
// from the identity, stretches linearly; the positions at s are the least-squares fit of the edges to
// the interpolated local maps (a graph-Laplacian solve), corrected so that the path starts at U_0
// and ends at V_0 exactly (s = 0 and s = 1 return copies of U_0 and V_0). Which path suits an
// input is measured by worst_area_ratio(): map_to_input tries the better one first.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <vector>

namespace meshfix_vol_map {

class BoundaryPath {
 public:
  // U0, V0: n x 3 (same surface F). rotation_aware = false gives the straight path.
  BoundaryPath(const Eigen::MatrixXd& U0, const Eigen::MatrixXd& V0, const Eigen::MatrixXi& F,
               bool rotation_aware);
  Eigen::MatrixXd at(double s) const;
  bool rotation_aware() const { return rotation_aware_; }
  // Largest |angle| of the unwrapped local rotations, radians (0 for the straight path).
  double max_rotation() const { return max_rotation_; }
  // Largest difference of unwrapped rotations across an edge, radians, and the largest endpoint
  // correction |V_0 - fit(1)| (diagnostics: both small for a smooth deformation).
  double max_edge_rotation_jump() const;
  double max_end_correction() const { return R1_.size() ? R1_.rowwise().norm().maxCoeff() : 0.0; }
  // Smallest ratio, over triangles of F and samples s = 1/16 .. 1, of the triangle's area on the
  // path to the area interpolated between U_0 and V_0 (1 = no collapse, near 0 = a triangle
  // degenerates on the way, -1 = it flips between two samples).
  double worst_area_ratio(const Eigen::MatrixXi& F) const;

 private:
  Eigen::MatrixXd raw(double s) const;  // the Laplacian fit before the endpoint correction

  Eigen::MatrixXd U0_, V0_, R0_, R1_;  // R0_, R1_: U0 - raw(0), V0 - raw(1)
  bool rotation_aware_;
  double max_rotation_ = 0;
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();  // dominant rotation axis
  std::vector<double> twist_;            // unwrapped rotation angle about axis_, per vertex
  std::vector<Eigen::Vector3d> swing_;   // log of the rest of the rotation, per vertex
  std::vector<Eigen::Matrix3d> stretch_; // symmetric stretch per vertex
  std::vector<std::pair<int, int>> edges_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> laplacian_;  // edge Laplacian + tiny pull
};

}  // namespace meshfix_vol_map
