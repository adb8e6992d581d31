#include "meshfix_vol_map/heat_geodesic.h"

#include <Eigen/SparseCholesky>
#include <cmath>

#include "meshfix_vol_map/tet_fem.h"

namespace meshfix_vol_map {

Eigen::VectorXd heat_geodesic(const Eigen::MatrixXd& V, const Eigen::MatrixXi& T,
                              const std::vector<int>& sources, double time_factor) {
  const Eigen::Index nv = V.rows();
  if (sources.empty() || T.rows() == 0) return {};
  for (int s : sources)
    if (s < 0 || s >= nv) return {};
  Eigen::SparseMatrix<double> G, K;
  Eigen::VectorXd vol, M;
  tet_gradient(V, T, G, vol);
  tet_stiffness_mass(V, T, K, M);
  double h = 0;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) h += (V.row(T(t, a)) - V.row(T(t, b))).norm();
  h /= 6.0 * T.rows();
  const double time = time_factor * h * h;
  // 1. heat: (M + t K) u = M δ
  Eigen::SparseMatrix<double> A = K * time;
  for (Eigen::Index i = 0; i < nv; ++i) A.coeffRef(i, i) += M(i);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> heat(A);
  if (heat.info() != Eigen::Success) return {};
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(nv);
  for (int s : sources) delta(s) = M(s);
  const Eigen::VectorXd u = heat.solve(delta);
  // 2. X = -∇u / |∇u| per tet
  Eigen::VectorXd X = -(G * u);
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    const double nrm = X.segment<3>(3 * t).norm();
    X.segment<3>(3 * t) = nrm > 0 ? Eigen::Vector3d(X.segment<3>(3 * t) / nrm) : Eigen::Vector3d::Zero();
  }
  // 3. K φ = Gᵀ vol X, with φ(sources[0]) = 0 to remove the constant null space.
  Eigen::VectorXd w(3 * T.rows());
  for (Eigen::Index t = 0; t < T.rows(); ++t) w.segment<3>(3 * t).setConstant(vol(t));
  const Eigen::VectorXd b = G.transpose() * w.cwiseProduct(X);
  const int pin = sources[0];
  std::vector<int> keep;
  std::vector<int> pos(nv, -1);
  for (Eigen::Index i = 0; i < nv; ++i)
    if (i != pin) pos[i] = static_cast<int>(keep.size()), keep.push_back(static_cast<int>(i));
  std::vector<Eigen::Triplet<double>> trip;
  for (int k = 0; k < K.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, k); it; ++it)
      if (pos[it.row()] >= 0 && pos[it.col()] >= 0) trip.emplace_back(pos[it.row()], pos[it.col()], it.value());
  Eigen::SparseMatrix<double> Kr(keep.size(), keep.size());
  Kr.setFromTriplets(trip.begin(), trip.end());
  Eigen::VectorXd br(keep.size());
  for (size_t i = 0; i < keep.size(); ++i) br(i) = b(keep[i]);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> poisson(Kr);
  if (poisson.info() != Eigen::Success) return {};
  const Eigen::VectorXd pr = poisson.solve(br);
  Eigen::VectorXd phi(nv);
  phi(pin) = 0;
  for (size_t i = 0; i < keep.size(); ++i) phi(keep[i]) = pr(i);
  double lo = INFINITY;
  for (int s : sources) lo = std::min(lo, phi(s));
  return phi.array() - lo;
}

}  // namespace meshfix_vol_map
