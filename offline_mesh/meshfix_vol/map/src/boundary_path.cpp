#include "meshfix_vol_map/boundary_path.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <queue>
#include <set>

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's inlined 3x3 JacobiSVD at -O3.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace meshfix_vol_map {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
constexpr double kPull = 1e-6;

Vector3d log_rotation(const Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Matrix3d exp_rotation(const Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-300) return Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

// Representation of the same rotation as w (angle + 2πk along its axis) closest to `near`.
Vector3d unwrap(const Vector3d& w, const Vector3d& near) {
  const double a = w.norm();
  if (a < 1e-12) {
    // identity: candidates are 2πk along near's axis
    const double b = near.norm();
    if (b < 1e-12) return w;
    const double k = std::round(b / (2 * M_PI));
    return near / b * (2 * M_PI * k);
  }
  const Vector3d axis = w / a;
  Vector3d best = w;
  double best_d = (w - near).norm();
  const double kc = std::round((axis.dot(near) - a) / (2 * M_PI));
  for (double k = kc - 1; k <= kc + 1; k += 1) {
    const Vector3d c = axis * (a + 2 * M_PI * k);
    const double d = (c - near).norm();
    if (d < best_d) best = c, best_d = d;
  }
  return best;
}

}  // namespace

BoundaryPath::BoundaryPath(const MatrixXd& U0, const MatrixXd& V0, const Eigen::MatrixXi& F,
                           bool rotation_aware)
    : U0_(U0), V0_(V0), rotation_aware_(rotation_aware) {
  if (!rotation_aware_) return;
  const int n = static_cast<int>(U0.rows());
  std::vector<std::set<int>> ring(n);
  std::vector<Vector3d> nu(n, Vector3d::Zero()), nv(n, Vector3d::Zero());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      ring[a].insert(b);
      ring[b].insert(a);
    }
    auto area_normal = [&](const MatrixXd& X) {
      const Vector3d a = X.row(F(f, 0)).transpose(), b = X.row(F(f, 1)).transpose(),
                     c = X.row(F(f, 2)).transpose();
      return Vector3d((b - a).cross(c - a));
    };
    const Vector3d au = area_normal(U0), av = area_normal(V0);
    for (int k = 0; k < 3; ++k) nu[F(f, k)] += au, nv[F(f, k)] += av;
  }
  std::vector<Vector3d> omega(n, Vector3d::Zero());
  stretch_.assign(n, Matrix3d::Identity());
  for (int i = 0; i < n; ++i) {
    if (ring[i].empty()) continue;
    double lu = 0, lv = 0;
    for (int j : ring[i]) lu += (U0.row(j) - U0.row(i)).norm(), lv += (V0.row(j) - V0.row(i)).norm();
    lu /= ring[i].size();
    lv /= ring[i].size();
    Matrix3d Suu = Matrix3d::Zero(), Svu = Matrix3d::Zero();
    for (int j : ring[i]) {
      const Vector3d u = (U0.row(j) - U0.row(i)).transpose(), v = (V0.row(j) - V0.row(i)).transpose();
      Suu += u * u.transpose();
      Svu += v * u.transpose();
    }
    // The normal pins the map's third direction (a one-ring alone is nearly planar).
    const Vector3d u = nu[i].normalized() * lu, v = nv[i].normalized() * lv;
    if (u.allFinite() && v.allFinite()) {
      Suu += u * u.transpose();
      Svu += v * u.transpose();
    }
    const Matrix3d A = Svu * Suu.inverse();
    if (!A.allFinite()) continue;
    Eigen::JacobiSVD<Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Matrix3d Us = svd.matrixU(), Vs = svd.matrixV();
    Vector3d sv = svd.singularValues();
    if ((Us * Vs.transpose()).determinant() < 0) Us.col(2) *= -1, sv(2) *= -1;
    omega[i] = log_rotation(Us * Vs.transpose());
    stretch_[i] = Vs * sv.asDiagonal() * Vs.transpose();
  }
  // Unwrap rotations breadth-first, each against the mean of its already unwrapped neighbours.
  std::vector<char> done(n, 0);
  for (int root = 0; root < n; ++root) {
    if (done[root]) continue;
    std::queue<int> q;
    q.push(root);
    done[root] = 1;
    while (!q.empty()) {
      const int i = q.front();
      q.pop();
      for (int j : ring[i]) {
        if (done[j]) continue;
        Vector3d near = Vector3d::Zero();
        int cnt = 0;
        for (int k : ring[j])
          if (done[k]) near += omega[k], ++cnt;
        omega[j] = unwrap(omega[j], near / std::max(cnt, 1));
        done[j] = 1;
        q.push(j);
      }
    }
  }
  omega_ = omega;
  for (const auto& w : omega_) max_rotation_ = std::max(max_rotation_, w.norm());
  for (int i = 0; i < n; ++i)
    for (int j : ring[i])
      if (i < j) edges_.push_back({i, j});
  // Graph Laplacian plus a tiny pull towards the straight path, which fixes the translation of
  // every connected component without favouring a vertex.
  std::vector<Eigen::Triplet<double>> trip;
  for (const auto& [i, j] : edges_) {
    trip.emplace_back(i, i, 1.0);
    trip.emplace_back(j, j, 1.0);
    trip.emplace_back(i, j, -1.0);
    trip.emplace_back(j, i, -1.0);
  }
  for (int i = 0; i < n; ++i) trip.emplace_back(i, i, kPull);
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(trip.begin(), trip.end());
  laplacian_.compute(L);
  if (laplacian_.info() != Eigen::Success) {
    rotation_aware_ = false;
    return;
  }
  R0_ = U0_ - raw(0);
  R1_ = V0_ - raw(1);
}

MatrixXd BoundaryPath::raw(double s) const {
  const int n = static_cast<int>(U0_.rows());
  std::vector<Matrix3d> M(n);
  for (int i = 0; i < n; ++i)
    M[i] = exp_rotation(s * omega_[i]) * ((1 - s) * Matrix3d::Identity() + s * stretch_[i]);
  MatrixXd b = MatrixXd::Zero(n, 3);
  for (const auto& [i, j] : edges_) {
    // edge (i -> j) wants x_j - x_i = ½ (M_i + M_j)(u_j - u_i)
    const Vector3d e = 0.5 * (M[i] + M[j]) * (U0_.row(j) - U0_.row(i)).transpose();
    b.row(j) += e.transpose();
    b.row(i) -= e.transpose();
  }
  b += kPull * ((1 - s) * U0_ + s * V0_);
  const MatrixXd x = laplacian_.solve(b);
  return x;
}

MatrixXd BoundaryPath::at(double s) const {
  if (s <= 0) return U0_;
  if (s >= 1) return V0_;
  if (!rotation_aware_) return U0_ + s * (V0_ - U0_);
  return raw(s) + (1 - s) * R0_ + s * R1_;
}

}  // namespace meshfix_vol_map
