// Winding numbers of a closed, possibly self-intersecting triangle mesh.
#pragma once

#include <Eigen/Core>

namespace meshfix_vol {

// W(i): integer winding number of the closed mesh (V, F) around point P.row(i): the signed number
// of times the surface wraps around it (+1 inside an outward oriented sphere). Computed by casting
// a ray per point through an AABB tree and counting signed crossings with exact predicates; a ray
// that grazes an edge or a vertex is recast in another direction. Points on the surface get
// Eigen's max int (undefined there).
Eigen::VectorXi winding_numbers(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                const Eigen::MatrixXd& P);

// Symmetric Hausdorff distance between the surfaces (VA, FA) and (VB, FB), measured from the
// vertices, edge midpoints and face barycenters of each to the exact closest point of the other
// (a lower bound of the true distance, tight for meshes of similar resolution).
double hausdorff_distance(const Eigen::MatrixXd& VA, const Eigen::MatrixXi& FA,
                          const Eigen::MatrixXd& VB, const Eigen::MatrixXi& FB);

}  // namespace meshfix_vol
