// Mass matrices and face areas of a triangle mesh.
#pragma once

#include <Eigen/Core>
#include <Eigen/Sparse>

namespace meshfix_vol {

// A: #F face areas.
Eigen::VectorXd face_areas(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// Full (consistent) finite-element mass matrix, thesis (4.3): D_ij = (area T1 + area T2) / 12 for
// an edge ij, D_ii = sum_j D_ij. Same sparsity pattern as cotmatrix(V, F).
Eigen::SparseMatrix<double> massmatrix_full(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// Lumped (barycentric) masses: M_i = one third of the area of the faces around vertex i.
Eigen::VectorXd massmatrix_barycentric(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

}  // namespace meshfix_vol
