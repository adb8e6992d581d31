// The comparison mesh that glues overlaps: tets of the region of positive winding number of a
// self-intersecting surface (the interior in the sense of Jacobson et al. 2013, simplified).
// A Delaunay tetrahedralization of the surface's vertices plus a regular grid of interior points
// (spacing `spacing`, default the mean edge length) is cut to the tets whose centroid has
// generalized winding number >= 0.5. Where the surface overlaps itself the region is one solid:
// distances and weights computed on it pass through the overlap.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace meshfix_vol_map {

// Generalized winding number of the closed triangle surface (V, F) at each row of Q (solid
// angles, Van Oosterom-Strackee).
Eigen::VectorXd winding_number(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                               const Eigen::MatrixXd& Q);

// TV, T: the glued mesh (positive tets, unused vertices removed). input_to_mesh[i] is the mesh
// vertex of surface vertex i, or -1 when no kept tet uses it. False + error when TetGen fails.
bool positive_winding_number_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                  Eigen::MatrixXd& TV, Eigen::MatrixXi& T,
                                  std::vector<int>& input_to_mesh, std::string& error,
                                  double spacing = 0);

}  // namespace meshfix_vol_map
