// Cotangent Laplacian (stiffness matrix) of a triangle mesh, thesis (4.4).
#pragma once

#include <Eigen/Core>
#include <Eigen/Sparse>

namespace meshfix_vol {

// L: #V x #V, L_ij = (cot a_ij + cot b_ij) / 2 for an edge ij (a, b: the angles opposite it),
// L_ii = -sum_j L_ij. Negative semi-definite; L * constant = 0.
Eigen::SparseMatrix<double> cotmatrix(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// C: #F x 3, C(f, k) = cot of the angle at corner k of face f, halved (the weight of the edge
// opposite corner k in f's contribution to cotmatrix).
Eigen::MatrixXd cotangent_weights(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

}  // namespace meshfix_vol
