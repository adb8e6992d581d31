// Biharmonic weights with Dirichlet conditions (thesis §5.5, Figs. 5.1, 5.12): for handle sets
// H_1..H_k, w_j minimizes ∫ (Δw)² (discretely wᵀ K M⁻¹ K w) subject to w_j = 1 on H_j and 0 on
// the other handles; a sparse solve, natural conditions on the rest of the boundary. Bounded
// biharmonic weights would need a QP solver (none is packaged with the dependencies).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace meshfix_vol_map {

// V, T: positive tet mesh; handles: vertex sets (non-empty, disjoint). Returns #V x k weights,
// or an empty matrix when the handles are unusable or the system is singular.
Eigen::MatrixXd biharmonic_weights(const Eigen::MatrixXd& V, const Eigen::MatrixXi& T,
                                   const std::vector<std::vector<int>>& handles);

}  // namespace meshfix_vol_map
