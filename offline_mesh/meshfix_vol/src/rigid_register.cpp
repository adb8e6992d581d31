#include <Eigen/Dense>
#include "meshfix_vol/rigid_register.h"

#include <Eigen/SVD>

namespace meshfix_vol {

Eigen::MatrixXd rigid_register(const Eigen::MatrixXd& U, const Eigen::MatrixXd& V,
                               const Eigen::VectorXd& w) {
  const double W = w.sum();
  const Eigen::RowVector3d cu = (w.asDiagonal() * U).colwise().sum() / W;
  const Eigen::RowVector3d cv = (w.asDiagonal() * V).colwise().sum() / W;
  const Eigen::MatrixXd Uc = U.rowwise() - cu, Vc = V.rowwise() - cv;
  const Eigen::Matrix3d S = Uc.transpose() * w.asDiagonal() * Vc;  // sum w u v^T
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  return (Uc * R.transpose()).rowwise() + cv;
}

}  // namespace meshfix_vol
