#include "meshfix_vol_map/tet_fem.h"

#include <Eigen/Dense>
#include <vector>

namespace meshfix_vol_map {

void tet_gradient(const Eigen::MatrixXd& V, const Eigen::MatrixXi& T,
                  Eigen::SparseMatrix<double>& G, Eigen::VectorXd& vol) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(12 * T.rows());
  vol.resize(T.rows());
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    Eigen::Matrix3d D;
    for (int k = 0; k < 3; ++k) D.col(k) = (V.row(T(t, k + 1)) - V.row(T(t, 0))).transpose();
    vol(t) = D.determinant() / 6;
    // grad of barycentric k (k = 1..3) is row k-1 of D^{-1}; grad of corner 0 is minus their sum.
    const Eigen::Matrix3d Di = D.inverse();
    for (int c = 0; c < 3; ++c) {
      trip.emplace_back(3 * t + c, T(t, 0), -(Di(0, c) + Di(1, c) + Di(2, c)));
      for (int k = 1; k < 4; ++k) trip.emplace_back(3 * t + c, T(t, k), Di(k - 1, c));
    }
  }
  G.resize(3 * T.rows(), V.rows());
  G.setFromTriplets(trip.begin(), trip.end());
}

void tet_stiffness_mass(const Eigen::MatrixXd& V, const Eigen::MatrixXi& T,
                        Eigen::SparseMatrix<double>& K, Eigen::VectorXd& M) {
  Eigen::SparseMatrix<double> G;
  Eigen::VectorXd vol;
  tet_gradient(V, T, G, vol);
  Eigen::VectorXd w(3 * T.rows());
  for (Eigen::Index t = 0; t < T.rows(); ++t) w.segment<3>(3 * t).setConstant(vol(t));
  K = G.transpose() * w.asDiagonal() * G;
  M = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    for (int k = 0; k < 4; ++k) M(T(t, k)) += vol(t) / 4;
}

}  // namespace meshfix_vol_map
