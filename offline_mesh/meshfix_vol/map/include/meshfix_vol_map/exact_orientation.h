// Exact sign of det[b-a, c-a, d-a] for the map stage (CGAL's filtered exact predicate; the
// validator has its own copy on purpose, so that it stays independent of the map).
#pragma once

#include <Eigen/Core>

namespace meshfix_vol_map {

// +1 positive, 0 flat, -1 negative, decided exactly for the given doubles.
int orient3d_exact(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& d);

// Number of tets of (V, T) that are not strictly positive, decided exactly.
long long count_nonpositive_tets(const Eigen::MatrixXd& V, const Eigen::MatrixXi& T);

}  // namespace meshfix_vol_map
