#include <Eigen/Dense>
#include "meshfix_vol/massmatrix.h"

#include <vector>

namespace meshfix_vol {

Eigen::VectorXd face_areas(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::VectorXd A(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    A[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  return A;
}

Eigen::SparseMatrix<double> massmatrix_full(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  const Eigen::VectorXd A = face_areas(V, F);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(12 * F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, (k + 1) % 3), j = F(f, (k + 2) % 3);
      const double w = A[f] / 12.0;
      t.emplace_back(i, j, w);
      t.emplace_back(j, i, w);
      t.emplace_back(i, i, w);
      t.emplace_back(j, j, w);
    }
  Eigen::SparseMatrix<double> D(V.rows(), V.rows());
  D.setFromTriplets(t.begin(), t.end());
  return D;
}

Eigen::VectorXd massmatrix_barycentric(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  const Eigen::VectorXd A = face_areas(V, F);
  Eigen::VectorXd M = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) M[F(f, k)] += A[f] / 3.0;
  return M;
}

}  // namespace meshfix_vol
