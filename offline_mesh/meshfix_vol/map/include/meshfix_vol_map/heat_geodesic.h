// Volumetric geodesic distance by the heat method (Crane, Weischedel, Wardetzky 2013) on a tet
// mesh: heat flow for time t = factor · h² (h the mean edge length), normalized negative heat
// gradient X, then the Poisson problem K φ = Gᵀ vol X; φ shifted to be 0 at the sources.
// On a consistently overlapping mesh (meshfix-vol's output) distances follow the volume of the
// shape, not the space it overlaps in.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace meshfix_vol_map {

// V, T: positive tet mesh (every vertex in some tet). sources: vertex indices (non-empty).
// Returns #V distances; empty when the mesh or the sources are unusable.
Eigen::VectorXd heat_geodesic(const Eigen::MatrixXd& V, const Eigen::MatrixXi& T,
                              const std::vector<int>& sources, double time_factor = 1.0);

}  // namespace meshfix_vol_map
