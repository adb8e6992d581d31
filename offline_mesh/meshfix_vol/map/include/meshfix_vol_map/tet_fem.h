// Linear finite elements on a tet mesh: the pieces the applications (§5.5) are built from.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace meshfix_vol_map {

// G: (3 #T) x #V gradient operator: rows 3t..3t+2 give the (constant) gradient on tet t of a
// piecewise-linear function given by its vertex values. vol: #T signed volumes.
void tet_gradient(const Eigen::MatrixXd& V, const Eigen::MatrixXi& T,
                  Eigen::SparseMatrix<double>& G, Eigen::VectorXd& vol);

// Stiffness K = Gᵀ diag(vol) G (the positive semi-definite cotangent Laplacian) and the lumped
// mass matrix M (a quarter of each tet's volume to each corner), diagonal, as a vector.
void tet_stiffness_mass(const Eigen::MatrixXd& V, const Eigen::MatrixXi& T,
                        Eigen::SparseMatrix<double>& K, Eigen::VectorXd& M);

}  // namespace meshfix_vol_map
