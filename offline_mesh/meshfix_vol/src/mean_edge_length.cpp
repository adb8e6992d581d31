#include "meshfix_vol/mean_edge_length.h"

namespace meshfix_vol {

double mean_edge_length(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  if (F.rows() == 0) return 0;
  double s = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) s += (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm();
  return s / (3.0 * static_cast<double>(F.rows()));
}

}  // namespace meshfix_vol
