// Globally optimal rigid registration (weighted Procrustes / Kabsch, Sorkine 2009).
#pragma once

#include <Eigen/Core>

namespace meshfix_vol {

// Returns R U + t (rows are points) for the rotation R (det +1) and translation t minimizing
// sum_i w_i |R u_i + t - v_i|^2. U, V: #V x 3; w: #V non-negative weights, not all zero.
Eigen::MatrixXd rigid_register(const Eigen::MatrixXd& U, const Eigen::MatrixXd& V,
                               const Eigen::VectorXd& w);

}  // namespace meshfix_vol
