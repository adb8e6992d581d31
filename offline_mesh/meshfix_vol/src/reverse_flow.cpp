#include "meshfix_vol/reverse_flow.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <stdexcept>

#include "meshfix_vol/cotmatrix.h"
#include "meshfix_vol/massmatrix.h"
#include "meshfix_vol/rigid_register.h"

namespace meshfix_vol {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Eigen::Matrix3d face_triangle(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int f) {
  Eigen::Matrix3d T;
  for (int k = 0; k < 3; ++k) T.row(k) = V.row(F(f, k));
  return T;
}

// One reverse step's ARAP + dynamics problem: rest state P, proximity target Y, forces f_ext.
class ArapStep {
 public:
  ArapStep(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F, const Eigen::MatrixXd& Y,
           const Eigen::MatrixXd& f_ext, double inertia, FixedSolve mode, ReverseFlowResult& stats)
      : P_(P), F_(F), Y_(Y), f_ext_(f_ext), mode_(mode), stats_(stats) {
    C_ = cotangent_weights(P, F);
    // Spokes and rims: each face's three edges enter the rotation fit of each of its three
    // corners, so the global matrix is three times the (positive) cotangent Laplacian.
    Eigen::SparseMatrix<double> K = -3.0 * cotmatrix(P, F);
    const Eigen::VectorXd m = massmatrix_barycentric(P, F);
    const double kdiag = K.diagonal().mean();
    stiffness_ = kdiag;
    alpha_ = inertia * kdiag / m.mean() * m;
    K.diagonal() += alpha_;  // explicit diagonal exists for every vertex of a closed mesh
    Q_ = K;
    Q_.makeCompressed();
    auto t0 = Clock::now();
    llt_.analyzePattern(Q_);
    llt_.factorize(Q_);
    stats_.factor_seconds += since(t0);
    if (llt_.info() != Eigen::Success) throw std::runtime_error("reverse flow: ARAP system not positive definite");
  }

  // Fixes more vertices at their positions in Y.
  void fix(const std::vector<int>& add) {
    for (int v : add)
      if (!fixed_flag(v)) {
        fixed_.push_back(v);
        is_fixed_[v] = 1;
      }
    refresh_constraints();
  }
  int fixed_count() const { return static_cast<int>(fixed_.size()); }
  double stiffness() const { return stiffness_; }  // mean diagonal of the ARAP matrix
  const Eigen::VectorXd& inertia_weights() const { return alpha_; }

  // Local-global iterations from U (in/out) until no vertex moves more than tol in an iteration
  // (or max_iterations). Returns the iterations done.
  int solve(Eigen::MatrixXd& U, int max_iterations, double tol) {
    for (int v : fixed_) U.row(v) = Y_.row(v);
    int it = 0;
    while (it < max_iterations) {
      auto t0 = Clock::now();
      const Eigen::MatrixXd B = rhs(U);
      stats_.local_seconds += since(t0);
      t0 = Clock::now();
      Eigen::MatrixXd next = global(B);
      stats_.solve_seconds += since(t0);
      ++it;
      const double moved = (next - U).rowwise().norm().maxCoeff();
      U = std::move(next);
      if (moved < tol) break;
    }
    stats_.iterations += it;
    return it;
  }

 private:
  bool fixed_flag(int v) {
    if (is_fixed_.size() != static_cast<size_t>(P_.rows())) is_fixed_.assign(static_cast<size_t>(P_.rows()), 0);
    return is_fixed_[static_cast<size_t>(v)] != 0;
  }

  // Local step (best rotations per vertex) and the global right-hand side they imply.
  Eigen::MatrixXd rhs(const Eigen::MatrixXd& U) const {
    const Eigen::Index n = P_.rows();
    std::vector<Eigen::Matrix3d> S(static_cast<size_t>(n), Eigen::Matrix3d::Zero());
    for (Eigen::Index f = 0; f < F_.rows(); ++f) {
      Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
      for (int k = 0; k < 3; ++k) {
        const int a = F_(f, (k + 1) % 3), b = F_(f, (k + 2) % 3);
        E += C_(f, k) * (P_.row(a) - P_.row(b)).transpose() * (U.row(a) - U.row(b));
      }
      for (int k = 0; k < 3; ++k) S[static_cast<size_t>(F_(f, k))] += E;
    }
    std::vector<Eigen::Matrix3d> R(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(S[static_cast<size_t>(i)], Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d Uu = svd.matrixU();
      Eigen::Matrix3d r = svd.matrixV() * Uu.transpose();
      if (r.determinant() < 0) {
        Uu.col(2) *= -1;  // smallest singular value: the cheapest reflection to undo
        r = svd.matrixV() * Uu.transpose();
      }
      R[static_cast<size_t>(i)] = r;
    }
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, 3);
    for (Eigen::Index f = 0; f < F_.rows(); ++f) {
      const Eigen::Matrix3d Rs = R[static_cast<size_t>(F_(f, 0))] + R[static_cast<size_t>(F_(f, 1))] +
                                 R[static_cast<size_t>(F_(f, 2))];
      for (int k = 0; k < 3; ++k) {
        const int a = F_(f, (k + 1) % 3), b = F_(f, (k + 2) % 3);
        const Eigen::RowVector3d d = C_(f, k) * (Rs * (P_.row(a) - P_.row(b)).transpose()).transpose();
        B.row(a) += d;
        B.row(b) -= d;
      }
    }
    B += alpha_.asDiagonal() * Y_;
    B += f_ext_;
    return B;
  }

  Eigen::MatrixXd global(const Eigen::MatrixXd& B) {
    if (fixed_.empty()) return llt_.solve(B);
    if (mode_ == FixedSolve::kRefactor) {
      // Q_c u = B - Q[:, fixed] y_fixed on free rows, u = y on fixed rows.
      Eigen::MatrixXd r = B;
      Eigen::MatrixXd yfix = Eigen::MatrixXd::Zero(P_.rows(), 3);
      for (int v : fixed_) yfix.row(v) = Y_.row(v);
      r -= Q_ * yfix;
      for (int v : fixed_) r.row(v) = Y_.row(v);
      return constrained_llt_.solve(r);
    }
    // Schur complement: u = Q^-1 B - Z lambda, Z = Q^-1 E, (E^T Z) lambda = E^T Q^-1 B - y.
    const Eigen::MatrixXd u0 = llt_.solve(B);
    Eigen::MatrixXd g(static_cast<Eigen::Index>(fixed_.size()), 3);
    for (size_t i = 0; i < fixed_.size(); ++i) g.row(static_cast<Eigen::Index>(i)) = u0.row(fixed_[i]) - Y_.row(fixed_[i]);
    const Eigen::MatrixXd lambda = schur_llt_.solve(g);
    return u0 - Z_ * lambda;
  }

  void refresh_constraints() {
    auto t0 = Clock::now();
    if (mode_ == FixedSolve::kRefactor) {
      Eigen::SparseMatrix<double> Qc = Q_;
      for (Eigen::Index col = 0; col < Qc.outerSize(); ++col)
        for (Eigen::SparseMatrix<double>::InnerIterator it(Qc, col); it; ++it) {
          const bool fr = is_fixed_[static_cast<size_t>(it.row())], fc = is_fixed_[static_cast<size_t>(it.col())];
          if (fr || fc) it.valueRef() = it.row() == it.col() ? 1.0 : 0.0;
        }
      if (!constrained_analyzed_) {
        constrained_llt_.analyzePattern(Qc);
        constrained_analyzed_ = true;
      }
      constrained_llt_.factorize(Qc);
      if (constrained_llt_.info() != Eigen::Success) throw std::runtime_error("reverse flow: constrained factorization failed");
    } else {
      const Eigen::Index old = Z_.cols(), k = static_cast<Eigen::Index>(fixed_.size());
      Z_.conservativeResize(P_.rows(), k);
      for (Eigen::Index i = old; i < k; ++i) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(P_.rows());
        e[fixed_[static_cast<size_t>(i)]] = 1;
        Z_.col(i) = llt_.solve(e);
      }
      Eigen::MatrixXd S(k, k);
      for (Eigen::Index i = 0; i < k; ++i) S.row(i) = Z_.row(fixed_[static_cast<size_t>(i)]);
      schur_llt_.compute(0.5 * (S + S.transpose()));
    }
    stats_.factor_seconds += since(t0);
  }

  const Eigen::MatrixXd& P_;
  const Eigen::MatrixXi& F_;
  const Eigen::MatrixXd& Y_;
  const Eigen::MatrixXd& f_ext_;
  FixedSolve mode_;
  ReverseFlowResult& stats_;
  Eigen::MatrixXd C_;
  Eigen::VectorXd alpha_;
  double stiffness_ = 0;
  Eigen::SparseMatrix<double> Q_;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt_, constrained_llt_;
  bool constrained_analyzed_ = false;
  std::vector<int> fixed_;
  std::vector<char> is_fixed_;
  Eigen::MatrixXd Z_;
  Eigen::LLT<Eigen::MatrixXd> schur_llt_;
};

struct Violations {
  std::vector<std::pair<int, int>> pairs;  // violating pairs (intersecting or closing in)
  std::vector<std::pair<int, int>> repel;  // all pairs that push each other away next step
};

// repel_near: faces within the margin repel too (only in the relaxation at t = 0: during the flow
// persistent near pairs would push soft parts around every step).
Violations find_contacts(const Eigen::MatrixXd& U, const Eigen::MatrixXd& Uprev, const Eigen::MatrixXi& F,
                         const SelfIntersections& detector, double margin, bool repel_near, ReverseFlowResult& stats) {
  auto t0 = Clock::now();
  Violations c;
  const Contacts found = detector.contacts(U, margin);
  c.pairs = found.intersecting;
  c.repel = c.pairs;
  if (margin > 0) {
    for (const NearPair& p : found.near) {
      if (repel_near) c.repel.emplace_back(p.first, p.second);
      const double before = triangle_distance(face_triangle(Uprev, F, p.first), face_triangle(Uprev, F, p.second));
      if (p.distance < before) c.pairs.emplace_back(p.first, p.second);
    }
  }
  stats.detected_pairs += static_cast<long long>(c.pairs.size());
  stats.detect_seconds += since(t0);
  return c;
}

// Repulsion between contacting faces: each vertex gets scale_i * (own barycenter - other's), with
// scale_i = weight * 1e-4 * (its dynamics weight alpha_i). A force alpha_i * c * d is what moving
// the vertex's proximity target by c * d would exert, so a freely floating part moves at most
// c * d = weight/1e4 * d per step (a tenth of the barycenter distance at the default 1000) whatever
// the resolution and however soft the ARAP modes are. Forces in plain mass units scale with h^3,
// and forces in stiffness units excite soft (bending) modes without bound: both were measured to
// blow meshes apart.
void add_repulsion(const Eigen::MatrixXd& U, const Eigen::MatrixXi& F, const std::set<std::pair<int, int>>& pairs,
                   const Eigen::VectorXd& scale, Eigen::MatrixXd& f_ext) {
  for (const auto& [a, b] : pairs) {
    if (a == b) continue;  // a degenerate face has no partner to push away from
    const Eigen::RowVector3d ba = (U.row(F(a, 0)) + U.row(F(a, 1)) + U.row(F(a, 2))) / 3.0;
    const Eigen::RowVector3d bb = (U.row(F(b, 0)) + U.row(F(b, 1)) + U.row(F(b, 2))) / 3.0;
    for (int k = 0; k < 3; ++k) {
      f_ext.row(F(a, k)) += scale[F(a, k)] * (ba - bb);
      f_ext.row(F(b, k)) += scale[F(b, k)] * (bb - ba);
    }
  }
}

}  // namespace

ReverseFlowResult reverse_flow(const std::vector<Eigen::MatrixXd>& states, const Eigen::MatrixXi& F,
                               const SelfIntersections& detector, const ReverseFlowOptions& options,
                               const std::function<void(int, int)>& progress) {
  if (states.empty()) throw std::invalid_argument("reverse flow: no flow states");
  ReverseFlowResult r;
  const int K = static_cast<int>(states.size()) - 1;
  Eigen::MatrixXd U = states.back();
  if (!detector.contacts(U).intersecting.empty()) throw std::invalid_argument("reverse flow: the last flow state still self-intersects");
  Eigen::MatrixXd f_ext = Eigen::MatrixXd::Zero(U.rows(), 3);
  const int total = K + options.relaxation_steps;
  double mean_edge = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) mean_edge += (states.front().row(F(f, k)) - states.front().row(F(f, (k + 1) % 3))).norm();
  mean_edge /= 3.0 * static_cast<double>(F.rows());

  // One reverse step towards rest state P, returning whether any margin violation remains.
  bool relaxing = false;
  auto step = [&](const Eigen::MatrixXd& P) {
    const Eigen::MatrixXd Uprev = U;
    const Eigen::VectorXd mass = massmatrix_barycentric(P, F);
    ArapStep arap(P, F, Uprev, f_ext, options.inertia, options.fixed_solve, r);
    Eigen::MatrixXd next_force = Eigen::MatrixXd::Zero(U.rows(), 3);
    Eigen::MatrixXd Unew = Uprev;
    const double tol = options.tolerance * mean_edge;
    arap.solve(Unew, options.iterations, tol);
    // Every pair in contact during this step (counted once) repels in the next one.
    std::set<std::pair<int, int>> repel;
    for (;;) {
      const Violations c = find_contacts(Unew, Uprev, F, detector, options.margin, relaxing, r);
      for (const auto& p : c.repel) repel.insert(p);
      if (c.pairs.empty()) break;
      std::vector<int> verts;
      for (const auto& [a, b] : c.pairs)
        for (int k = 0; k < 3; ++k) {
          verts.push_back(F(a, k));
          verts.push_back(F(b, k));
        }
      const int before = arap.fixed_count();
      arap.fix(verts);
      if (arap.fixed_count() == before)
        throw std::logic_error("reverse flow: a contact between fully fixed faces (previous state not clean)");
      ++r.contact_rounds;
      arap.solve(Unew, options.iterations, tol);
    }
    r.max_fixed_vertices = std::max(r.max_fixed_vertices, arap.fixed_count());
    const Eigen::VectorXd scale = options.repulsion * 1e-4 * arap.inertia_weights();
    add_repulsion(Unew, F, repel, scale, next_force);
    f_ext = next_force;
    auto t0 = Clock::now();
    // A rotation rounds every coordinate: on a barely separated state that can create an
    // intersection, so a registration that does is dropped for this step.
    Eigen::MatrixXd registered = rigid_register(Unew, P, mass);
    r.register_seconds += since(t0);
    t0 = Clock::now();
    const bool clean = detector.contacts(registered).intersecting.empty();
    r.detect_seconds += since(t0);
    const double moved = (Unew - Uprev).rowwise().norm().maxCoeff();
    r.registrations_dropped += !clean;
    U = clean ? std::move(registered) : std::move(Unew);
    ++r.steps;
    return moved;
  };

  double last_moved = 0;
  for (int k = K; k >= 1; --k) {
    last_moved = step(states[static_cast<size_t>(k - 1)]);
    if (progress) progress(K - k + 1, total);
  }
  // Relaxation at t = 0 (only after a flow): more steps with V_0 as rest state while the surface
  // still moves (the dynamics' drag leaves each step short of the optimum) or faces are closer
  // than the margin (the repulsion pushes them apart).
  relaxing = true;
  for (int i = 0; K > 0 && i < options.relaxation_steps; ++i) {
    const bool near = options.margin > 0 && !detector.contacts(U, options.margin).near.empty();
    if (!near && last_moved < options.tolerance * mean_edge) break;
    last_moved = step(states.front());
    ++r.relaxation_steps;
    if (progress) progress(K + i + 1, total);
  }
  if (progress) progress(total, total);
  r.U0 = U;
  r.intersection_free = detector.intersecting_pairs(U).empty();  // CGAL PMP's own answer
  r.min_separation = options.margin;
  if (options.margin > 0) {
    const auto near = detector.near_pairs(U, options.margin);
    r.near_pairs = static_cast<int>(near.size());
    for (const NearPair& p : near) r.min_separation = std::min(r.min_separation, p.distance);
  }
  return r;
}

}  // namespace meshfix_vol
