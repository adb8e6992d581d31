// Mean edge length of a triangle mesh: the length unit of meshfix-vol's tolerances and repairs.
#pragma once

#include <Eigen/Core>

namespace meshfix_vol {

// Mean over the faces' edges (an interior edge counts once per face, as in libigl's
// avg_edge_length over halfedges); 0 for an empty F.
double mean_edge_length(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

}  // namespace meshfix_vol
