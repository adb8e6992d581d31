#include <Eigen/Dense>
#include "meshfix_vol/cmcf_flow.h"

#include <Eigen/SparseCholesky>
#include <chrono>
#include <stdexcept>

#include "meshfix_vol/cotmatrix.h"
#include "meshfix_vol/massmatrix.h"

namespace meshfix_vol {
namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Rescales V in place to total area 1 about its area-weighted centroid moved to 0.
void renormalize(Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  const Normalization n = unit_area_normalization(V, F);
  V = n.apply(V);
}
}  // namespace

Eigen::MatrixXd Normalization::apply(const Eigen::MatrixXd& V) const {
  return (V.rowwise() - center) * scale;
}
Eigen::MatrixXd Normalization::invert(const Eigen::MatrixXd& Vn) const {
  return (Vn / scale).rowwise() + center;
}

Normalization unit_area_normalization(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  const Eigen::VectorXd A = face_areas(V, F);
  const double total = A.sum();
  if (!(total > 0)) throw std::invalid_argument("surface has zero area");
  Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    c += A[f] * (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
  Normalization n;
  n.center = c / total;
  n.scale = 1.0 / std::sqrt(total);
  return n;
}

CmcfResult cmcf_flow(const Eigen::MatrixXd& V0n, const Eigen::MatrixXi& F,
                     const SelfIntersections& detector, const CmcfOptions& options,
                     const std::function<void(int, int)>& progress) {
  CmcfResult r;
  r.states.push_back(V0n);
  auto t0 = std::chrono::steady_clock::now();
  int pairs = static_cast<int>(detector.contacts(V0n).intersecting.size());
  r.detect_seconds += seconds_since(t0);
  r.counted_seconds += seconds_since(t0);
  r.detected_pairs += pairs;
  r.pairs.push_back(pairs);
  if (progress) progress(0, pairs);
  if (pairs == 0) {
    r.intersection_free = true;
    return r;
  }
  const Eigen::SparseMatrix<double> L0 = cotmatrix(V0n, F);
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt;
  bool analyzed = false;
  Eigen::MatrixXd V = V0n;
  for (int k = 1; k <= options.max_steps; ++k) {
    t0 = std::chrono::steady_clock::now();
    const Eigen::SparseMatrix<double> D = massmatrix_full(V, F);
    const Eigen::SparseMatrix<double> A = D - options.time_step * L0;
    if (!analyzed) {
      llt.analyzePattern(A);
      analyzed = true;
    }
    llt.factorize(A);
    if (llt.info() != Eigen::Success)
      throw std::runtime_error("cMCF: the flow's linear system became singular at step " +
                               std::to_string(k));
    Eigen::MatrixXd next = llt.solve(D * V);
    if (!next.allFinite()) throw std::runtime_error("cMCF: non-finite positions at step " + std::to_string(k));
    renormalize(next, F);
    V = std::move(next);
    r.solve_seconds += seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    // Between the first and the last state only "any intersection left?" matters: CGAL's
    // early-exit test answers it; the full list is made for the final, intersection-free state
    // (empty) and every tenth step (progress, pairs/s).
    const bool count = k % 10 == 0;
    if (count) {
      pairs = static_cast<int>(detector.contacts(V).intersecting.size());
      r.detected_pairs += pairs;
      r.counted_seconds += seconds_since(t0);
    } else {
      pairs = detector.any(V) ? -1 : 0;
    }
    r.detect_seconds += seconds_since(t0);
    r.states.push_back(V);
    r.pairs.push_back(pairs);
    if (progress) progress(k, pairs);
    if (pairs == 0) {
      r.intersection_free = true;
      return r;
    }
  }
  return r;
}

}  // namespace meshfix_vol
