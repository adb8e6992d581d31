#include <Eigen/Dense>
#include "meshfix_vol/cmcf_flow.h"

#include <Eigen/SparseCholesky>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshfix_vol/cotmatrix.h"
#include "meshfix_vol/massmatrix.h"
#include "vertex_rings.h"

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

// Why the flow's system is singular, when it is because a component lost its area: cMCF shrinks
// a small closed component (assimp's spider: its eyes) to a point long before the rest, and L_0
// cannot hold a component without mass. "" when no component shrank below 1e-6 of its share.
std::string collapsed_component(const Eigen::MatrixXd& V0, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  std::vector<int> comp;
  const int n = detail::face_components(F, V.rows(), comp);
  if (n < 2) return "";
  const Eigen::VectorXd a0 = face_areas(V0, F), a = face_areas(V, F);
  std::vector<double> c0(static_cast<size_t>(n), 0.0), c(static_cast<size_t>(n), 0.0);
  std::vector<int> faces(static_cast<size_t>(n), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    c0[static_cast<size_t>(comp[static_cast<size_t>(f)])] += a0(f);
    c[static_cast<size_t>(comp[static_cast<size_t>(f)])] += a(f);
    ++faces[static_cast<size_t>(comp[static_cast<size_t>(f)])];
  }
  int worst = 0;
  for (int i = 1; i < n; ++i)
    if (c[static_cast<size_t>(i)] * c0[static_cast<size_t>(worst)] < c[static_cast<size_t>(worst)] * c0[static_cast<size_t>(i)])
      worst = i;
  const size_t w = static_cast<size_t>(worst);
  if (!(c[w] < 1e-6 * c0[w])) return "";
  Eigen::Index first = 0;
  while (comp[static_cast<size_t>(first)] != worst) ++first;
  char b[400];
  std::snprintf(b, sizeof b,
                ": component %d of %d (%d faces from face %ld, %.3g of the surface's area at the start) has shrunk "
                "to a point (area %.3g of its own at the start); cMCF shrinks small closed components first, "
                "and a component without area holds the system no more (remove it, or mesh it on its own)",
                worst, n, faces[w], static_cast<long>(first), c0[w], c[w] / c0[w]);
  return b;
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
      throw std::runtime_error("cMCF: the flow's linear system became singular at step " + std::to_string(k) +
                               collapsed_component(V0n, V, F));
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
