#include <Eigen/Dense>
#include "meshfix_vol/cotmatrix.h"

#include <vector>

namespace meshfix_vol {

Eigen::MatrixXd cotangent_weights(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::MatrixXd C(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = V.row(F(f, k)), b = V.row(F(f, (k + 1) % 3)), c = V.row(F(f, (k + 2) % 3));
      const Eigen::Vector3d u = b - a, v = c - a;
      const double s = u.cross(v).norm();
      // A zero-area face has no defined angle; weight 0 keeps the matrix finite.
      C(f, k) = s > 0 ? 0.5 * u.dot(v) / s : 0.0;
    }
  }
  return C;
}

Eigen::SparseMatrix<double> cotmatrix(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  const Eigen::MatrixXd C = cotangent_weights(V, F);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(12 * F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, (k + 1) % 3), j = F(f, (k + 2) % 3);
      const double w = C(f, k);
      t.emplace_back(i, j, w);
      t.emplace_back(j, i, w);
      t.emplace_back(i, i, -w);
      t.emplace_back(j, j, -w);
    }
  Eigen::SparseMatrix<double> L(V.rows(), V.rows());
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

}  // namespace meshfix_vol
