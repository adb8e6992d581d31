// One increment of umbrella smoothing of the vertices S (the rest fixed), shared by the repairs
// that smooth a few vertices (unfold_folds, smooth_flaps).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace meshfix_vol {
namespace detail {

// Z = Y with every vertex v of S moved `step` of the way to the mean of its neighbours in Y.
// Returns the largest distance of a moved vertex from its position in V (the input) and sets
// `moved` to the largest move of this increment.
inline double umbrella_step(const Eigen::MatrixXd& Y, const std::vector<int>& S,
                            const std::vector<std::vector<int>>& nbrs, double step, const Eigen::MatrixXd& V,
                            Eigen::MatrixXd& Z, double* moved = nullptr) {
  Z = Y;
  double disp = 0, most = 0;
  for (int v : S) {
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    for (int w : nbrs[static_cast<size_t>(v)]) c += Y.row(w);
    c /= static_cast<double>(nbrs[static_cast<size_t>(v)].size());
    Z.row(v) = Y.row(v) + step * (c - Y.row(v));
    most = std::max(most, (Z.row(v) - Y.row(v)).norm());
    disp = std::max(disp, (Z.row(v) - V.row(v)).norm());
  }
  if (moved) *moved = most;
  return disp;
}

}  // namespace detail
}  // namespace meshfix_vol
