#include "meshfix_vol_map/biharmonic_weights.h"

#include <Eigen/SparseCholesky>

#include "meshfix_vol_map/tet_fem.h"

namespace meshfix_vol_map {

Eigen::MatrixXd biharmonic_weights(const Eigen::MatrixXd& V, const Eigen::MatrixXi& T,
                                   const std::vector<std::vector<int>>& handles) {
  const Eigen::Index nv = V.rows();
  const int k = static_cast<int>(handles.size());
  if (k == 0) return {};
  std::vector<int> owner(nv, -1);
  for (int j = 0; j < k; ++j) {
    if (handles[j].empty()) return {};
    for (int v : handles[j]) {
      if (v < 0 || v >= nv || owner[v] >= 0) return {};
      owner[v] = j;
    }
  }
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd M;
  tet_stiffness_mass(V, T, K, M);
  for (Eigen::Index i = 0; i < nv; ++i)
    if (!(M(i) > 0)) return {};
  const Eigen::SparseMatrix<double> Q = K * M.cwiseInverse().asDiagonal() * K;
  std::vector<int> pos(nv, -1);
  int nfree = 0;
  for (Eigen::Index i = 0; i < nv; ++i)
    if (owner[i] < 0) pos[i] = nfree++;
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(nv, k);
  for (Eigen::Index i = 0; i < nv; ++i)
    if (owner[i] >= 0) W(i, owner[i]) = 1;
  if (nfree == 0) return W;
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nfree, k);
  for (int c = 0; c < Q.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Q, c); it; ++it) {
      const int r = pos[it.row()];
      if (r < 0) continue;
      if (pos[it.col()] >= 0) trip.emplace_back(r, pos[it.col()], it.value());
      else rhs(r, owner[it.col()]) -= it.value();
    }
  Eigen::SparseMatrix<double> A(nfree, nfree);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success) return {};
  const Eigen::MatrixXd x = solver.solve(rhs);
  for (Eigen::Index i = 0; i < nv; ++i)
    if (pos[i] >= 0) W.row(i) = x.row(pos[i]);
  return W;
}

}  // namespace meshfix_vol_map
