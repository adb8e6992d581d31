#include "meshfix_vol_map/boundary_path.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <queue>
#include <set>

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's inlined 3x3 JacobiSVD at -O3.
#if !defined(__clang__)  // clang has no such warning (-Werror on the unknown option: the fuzz preset)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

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

// Twist angle of R about the unit axis n (swing-twist decomposition), in (-π, π].
double twist_angle(const Matrix3d& R, const Vector3d& n) {
  const Eigen::Quaterniond q(R);
  return 2 * std::atan2(q.vec().dot(n), q.w());
}

// theta + 2πk closest to `near`.
double unwrap_angle(double theta, double near) {
  return theta + 2 * M_PI * std::round((near - theta) / (2 * M_PI));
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
  std::vector<Matrix3d> rot(n, Matrix3d::Identity());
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
    rot[i] = Us * Vs.transpose();
    stretch_[i] = Vs * sv.asDiagonal() * Vs.transpose();
  }
  // Angles beyond π (a bar bent past a full turn) exist only as a winding around an axis, and
  // the axis-angle logarithm is singular near 2π, so each rotation is split into a twist about
  // the dominant axis (an unwrapped scalar angle) and a small remaining rotation (its log).
  Matrix3d C = Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Vector3d w = log_rotation(rot[i]);
    C += w * w.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Matrix3d> eig(C);
  axis_ = eig.eigenvectors().col(2).normalized();
  if (!axis_.allFinite()) axis_ = Vector3d::UnitZ();
  twist_.assign(n, 0.0);
  swing_.assign(n, Vector3d::Zero());
  for (int i = 0; i < n; ++i) twist_[i] = twist_angle(rot[i], axis_);
  std::vector<char> done(n, 0);
  for (int root = 0; root < n; ++root) {  // breadth-first, against the mean of unwrapped neighbours
    if (done[root]) continue;
    std::queue<int> q;
    q.push(root);
    done[root] = 1;
    while (!q.empty()) {
      const int i = q.front();
      q.pop();
      for (int j : ring[i]) {
        if (done[j]) continue;
        double near = 0;
        int cnt = 0;
        for (int k : ring[j])
          if (done[k]) near += twist_[k], ++cnt;
        twist_[j] = unwrap_angle(twist_[j], near / std::max(cnt, 1));
        done[j] = 1;
        q.push(j);
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    swing_[i] = log_rotation(Eigen::AngleAxisd(-twist_[i], axis_).toRotationMatrix() * rot[i]);
    max_rotation_ = std::max(max_rotation_, std::abs(twist_[i]) + swing_[i].norm());
  }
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
    M[i] = Eigen::AngleAxisd(s * twist_[i], axis_).toRotationMatrix() * exp_rotation(s * swing_[i]) *
           ((1 - s) * Matrix3d::Identity() + s * stretch_[i]);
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

double BoundaryPath::max_edge_rotation_jump() const {
  double m = 0;
  for (const auto& [i, j] : edges_)
    m = std::max(m, std::abs(twist_[i] - twist_[j]) + (swing_[i] - swing_[j]).norm());
  return m;
}

double BoundaryPath::worst_area_ratio(const Eigen::MatrixXi& F) const {
  // |area| relative to the interpolated area, and a flip (normal reversing between consecutive
  // samples, which are close enough for any continuous turn) counts as -1.
  auto normal = [&](const MatrixXd& X, Eigen::Index f) {
    const Vector3d a = X.row(F(f, 0)).transpose(), b = X.row(F(f, 1)).transpose(), c = X.row(F(f, 2)).transpose();
    return Vector3d((b - a).cross(c - a));
  };
  constexpr int kSamples = 16;
  double worst = INFINITY;
  MatrixXd prev = U0_;
  for (int k = 1; k <= kSamples; ++k) {
    const double s = static_cast<double>(k) / kSamples;
    const MatrixXd X = at(s);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Vector3d nx = normal(X, f);
      const double ideal = (1 - s) * normal(U0_, f).norm() + s * normal(V0_, f).norm();
      if (!(ideal > 0)) continue;
      const double ratio = nx.dot(normal(prev, f)) <= 0 ? -1.0 : nx.norm() / ideal;
      worst = std::min(worst, ratio);
    }
    prev = X;
  }
  return worst;
}

MatrixXd BoundaryPath::at(double s) const {
  if (s <= 0) return U0_;
  if (s >= 1) return V0_;
  if (!rotation_aware_) return U0_ + s * (V0_ - U0_);
  return raw(s) + (1 - s) * R0_ + s * R1_;
}

}  // namespace meshfix_vol_map
