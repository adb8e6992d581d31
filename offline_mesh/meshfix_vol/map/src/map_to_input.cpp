#include "meshfix_vol_map/map_to_input.h"

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's inlined 3x3 JacobiSVD at -O3.
#if !defined(__clang__)  // clang has no such warning (-Werror on the unknown option: the fuzz preset)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "meshfix_vol/check_input.h"
#include "meshfix_vol/crumpled_vertices.h"
#include "meshfix_vol_map/boundary_path.h"
#include "meshfix_vol_map/exact_orientation.h"
#include "meshfix_vol_map/improve_dihedral_angles.h"
#include "meshfix_vol_map/split_boundary_only_elements.h"
#include "tet_splitter.h"

namespace meshfix_vol_map {
namespace {

using Eigen::Index;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::MatrixXi;
using Eigen::Vector3d;
using Mat43 = Eigen::Matrix<double, 4, 3>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxWeight = 1e6;

Matrix3d edge_matrix(const MatrixXd& X, const MatrixXi& T, Index t) {
  Matrix3d D;
  for (int k = 0; k < 3; ++k) D.col(k) = (X.row(T(t, k + 1)) - X.row(T(t, 0))).transpose();
  return D;
}

// Symmetric Dirichlet density |J|² + |J⁻¹|² (6 at a rotation), +inf when J is not positive.
double sym_dirichlet(const Matrix3d& J) {
  const double d = J.determinant();
  if (!(d > 0) || !std::isfinite(d)) return kInf;
  return J.squaredNorm() + J.inverse().squaredNorm();
}

// Smallest t in (0, cap] with p(t) = c3 t³ + c2 t² + c1 t + c0 <= 0, given p(0) > 0; +inf if none.
double first_nonpositive(double c3, double c2, double c1, double c0, double cap) {
  auto p = [&](double t) { return ((c3 * t + c2) * t + c1) * t + c0; };
  std::array<double, 4> br = {0, cap, cap, cap};
  int nb = 1;
  // critical points: 3 c3 t² + 2 c2 t + c1 = 0
  const double a = 3 * c3, b = 2 * c2, c = c1;
  if (a != 0) {
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      const double q = -0.5 * (b + std::copysign(sq, b));
      double r1 = q / a, r2 = q != 0 ? c / q : r1;
      if (r1 > r2) std::swap(r1, r2);
      if (r1 > 0 && r1 < cap) br[nb++] = r1;
      if (r2 > 0 && r2 < cap && r2 != r1) br[nb++] = r2;
    }
  } else if (b != 0) {
    const double r = -c / b;
    if (r > 0 && r < cap) br[nb++] = r;
  }
  br[nb++] = cap;
  std::sort(br.begin(), br.begin() + nb);
  for (int i = 1; i < nb; ++i) {
    if (p(br[i]) <= 0) {
      double lo = br[i - 1], hi = br[i];  // p(lo) > 0 >= p(hi), monotone in between
      for (int it = 0; it < 80 && hi - lo > 1e-15 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (p(mid) > 0 ? lo : hi) = mid;
      }
      return lo;
    }
  }
  return kInf;
}

// SLIM on the symmetric Dirichlet energy with the first n vertices prescribed.
class Slim {
 public:
  Slim(const MatrixXd& rest, const MatrixXd& cur, const MatrixXi& T, int n)
      : rest_(rest), X(cur), T(T), n_(n) {
    setup();
  }

  MatrixXd rest_;
  MatrixXd X;
  MatrixXi T;

  int num_free() const { return static_cast<int>(X.rows()) - n_; }

  double energy(const MatrixXd& P) const {
    double e = 0;
    for (Index t = 0; t < T.rows(); ++t) {
      const double d = sym_dirichlet(edge_matrix(P, T, t) * dinv_[t]);
      if (d == kInf) return kInf;
      e += vol_[t] * d;
    }
    return e;
  }
  double total_volume() const { return total_vol_; }
  std::vector<double> densities() const {
    std::vector<double> d(T.rows());
    for (Index t = 0; t < T.rows(); ++t) d[t] = sym_dirichlet(edge_matrix(X, T, t) * dinv_[t]);
    return d;
  }

  // SLIM direction towards the proxy optimum with the boundary at B (n x 3). D: #X x 3.
  bool direction(const MatrixXd& B, MatrixXd& D) {
    const int nf = num_free();
    D.setZero(X.rows(), 3);
    D.topRows(n_) = B - X.topRows(n_);
    if (nf == 0) return true;
    std::fill(H_.valuePtr(), H_.valuePtr() + H_.nonZeros(), 0.0);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(3 * nf);
    for (Index t = 0; t < T.rows(); ++t) {
      const Matrix3d J = edge_matrix(X, T, t) * dinv_[t];
      Eigen::JacobiSVD<Matrix3d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Matrix3d U = svd.matrixU(), V = svd.matrixV();
      Vector3d s = svd.singularValues();
      if (U.determinant() < 0) U.col(2) *= -1, s(2) *= -1;
      if (V.determinant() < 0) V.col(2) *= -1, s(2) *= -1;
      Vector3d w2;
      for (int k = 0; k < 3; ++k) {
        const double sk = std::max(s(k), 1e-12);
        // SLIM weight of the symmetric Dirichlet energy: w² = f'(σ) / (2(σ-1)), f = σ² + σ⁻²;
        // its limit at σ = 1 is 4.
        w2(k) = std::abs(sk - 1) < 1e-8 ? 4.0 : (sk - std::pow(sk, -3)) / (sk - 1);
        // Nearly flat tets would give weights near σ⁻³ and a system LDLT cannot factor; the
        // clamp only slows the proxy there (the line search still sees the true energy).
        w2(k) = std::min(w2(k), kMaxWeight);
      }
      const Matrix3d W2 = U * w2.asDiagonal() * U.transpose();
      const Matrix3d R = U * V.transpose();
      const Mat43& G = g_[t];
      const Eigen::Matrix4d GG = G * G.transpose();
      const Eigen::Matrix<double, 3, 4> RG = vol_[t] * W2 * R * G.transpose();
      for (int a = 0; a < 4; ++a) {
        const int va = T(t, a);
        if (va < n_) continue;
        const int ra = 3 * (va - n_);
        rhs.segment<3>(ra) += RG.col(a);
        for (int b = 0; b < 4; ++b) {
          const int vb = T(t, b);
          const Matrix3d blk = vol_[t] * GG(a, b) * W2;
          if (vb < n_) {
            rhs.segment<3>(ra) -= blk * B.row(vb).transpose();
          } else {
            const int* sl = &slot_[(t * 16 + a * 4 + b) * 3];
            for (int c = 0; c < 3; ++c)
              for (int r = 0; r < 3; ++r) H_.valuePtr()[sl[c] + r] += blk(r, c);
          }
        }
      }
    }
    ldlt_.factorize(H_);
    if (ldlt_.info() != Eigen::Success) return false;
    const Eigen::VectorXd x = ldlt_.solve(rhs);
    if (!x.allFinite()) return false;
    for (int i = 0; i < nf; ++i) D.row(n_ + i) = x.segment<3>(3 * i).transpose() - X.row(n_ + i);
    return true;
  }

  // Largest step in (0, cap] along D that keeps every tet positive (+inf: all of cap is safe).
  double max_step(const MatrixXd& D, double cap) const {
    double tmax = kInf;
    for (Index t = 0; t < T.rows(); ++t) {
      const Matrix3d A = edge_matrix(X, T, t), Bm = edge_matrix(D, T, t);
      const double c0 = A.determinant(), c3 = Bm.determinant();
      double c1 = 0, c2 = 0;
      for (int k = 0; k < 3; ++k) {
        Matrix3d M1 = A, M2 = Bm;
        M1.col(k) = Bm.col(k);
        M2.col(k) = A.col(k);
        c1 += M1.determinant();
        c2 += M2.determinant();
      }
      tmax = std::min(tmax, first_nonpositive(c3, c2, c1, c0, std::min(cap, tmax)));
    }
    return tmax;
  }

 private:
  void setup() {
    const Index m = T.rows();
    dinv_.resize(m);
    vol_.resize(m);
    g_.resize(m);
    total_vol_ = 0;
    Mat43 E;
    E << -1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1;
    for (Index t = 0; t < m; ++t) {
      const Matrix3d Dr = edge_matrix(rest_, T, t);
      dinv_[t] = Dr.inverse();
      vol_[t] = Dr.determinant() / 6;
      total_vol_ += vol_[t];
      g_[t] = E * dinv_[t];
    }
    const int nf = num_free();
    if (nf == 0) return;
    std::vector<std::pair<int, int>> pairs;
    pairs.reserve(16 * m);
    for (Index t = 0; t < m; ++t)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
          if (T(t, a) >= n_ && T(t, b) >= n_) pairs.push_back({T(t, b) - n_, T(t, a) - n_});
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(9 * pairs.size());
    for (const auto& [col, row] : pairs)
      for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) trip.emplace_back(3 * row + r, 3 * col + c, 1.0);
    H_.resize(3 * nf, 3 * nf);
    H_.setFromTriplets(trip.begin(), trip.end());
    H_.makeCompressed();
    slot_.assign(static_cast<size_t>(m) * 48, -1);
    for (Index t = 0; t < m; ++t)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          if (T(t, a) < n_ || T(t, b) < n_) continue;
          const int row = 3 * (T(t, a) - n_);
          for (int c = 0; c < 3; ++c) {
            const int col = 3 * (T(t, b) - n_) + c;
            const int* beg = H_.innerIndexPtr() + H_.outerIndexPtr()[col];
            const int* end = H_.innerIndexPtr() + H_.outerIndexPtr()[col + 1];
            slot_[(t * 16 + a * 4 + b) * 3 + c] =
                static_cast<int>(std::lower_bound(beg, end, row) - H_.innerIndexPtr());
          }
        }
    ldlt_.analyzePattern(H_);
  }

  int n_;
  std::vector<Matrix3d> dinv_;
  std::vector<double> vol_;
  std::vector<Mat43> g_;
  double total_vol_ = 0;
  Eigen::SparseMatrix<double> H_;
  std::vector<int> slot_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string precheck(const MatrixXd& U, const MatrixXi& T, const MatrixXd& V0, const MatrixXi& F) {
  const Index n = V0.rows();
  if (U.cols() != 3 || V0.cols() != 3 || T.cols() != 4 || F.cols() != 3)
    return "wrong matrix widths (U, V0: 3 columns; T: 4; F: 3)";
  if (n == 0 || F.rows() == 0 || T.rows() == 0) return "empty input";
  if (U.rows() < n)
    return "the tet mesh has " + std::to_string(U.rows()) + " vertices, fewer than the " +
           std::to_string(n) + " surface vertices";
  if (!U.allFinite() || !V0.allFinite()) return "non-finite coordinates";
  if (T.minCoeff() < 0 || T.maxCoeff() >= U.rows()) return "tet index out of range";
  if (F.minCoeff() < 0 || F.maxCoeff() >= n) return "triangle index out of range";
  const long long bad = count_nonpositive_tets(U, T);
  if (bad) return std::to_string(bad) + " tets of the U_0 mesh are not positive (exact)";
  // Boundary faces of T must be exactly the input triangles.
  std::set<std::array<int, 3>> input, boundary;
  for (Index f = 0; f < F.rows(); ++f) {
    std::array<int, 3> k = {F(f, 0), F(f, 1), F(f, 2)};
    std::sort(k.begin(), k.end());
    input.insert(k);
  }
  std::set<std::array<int, 3>> seen, twice;
  for (Index t = 0; t < T.rows(); ++t)
    for (int o = 0; o < 4; ++o) {
      std::array<int, 3> k;
      int j = 0;
      for (int i = 0; i < 4; ++i)
        if (i != o) k[j++] = T(t, i);
      std::sort(k.begin(), k.end());
      if (!seen.insert(k).second) twice.insert(k);
    }
  long long extra = 0, missing = 0;
  for (const auto& k : seen)
    if (!twice.count(k) && !input.count(k)) ++extra;
  for (const auto& k : input)
    if (!seen.count(k) || twice.count(k)) ++missing;
  if (extra || missing)
    return "the U_0 tet mesh does not conform to the input triangles (" + std::to_string(missing) +
           " input triangles are no boundary face, " + std::to_string(extra) +
           " boundary faces are no input triangle)";
  return "";
}

// One homotopy along `path` from the state (U, T) (rest = current = U) until the boundary is at
// V0 or a budget runs out; fills `res` (valid or the best attempt). `deadline`: seconds since t0.
void run_homotopy(const MatrixXd& U, const MatrixXi& T, const MatrixXd& V0, int n,
                  const BoundaryPath& path, const MapToInputOptions& opt, Clock::time_point t0,
                  double deadline, MapToInputResult& res) {
  auto fail = [&](const std::string& why) {
    res.message = why;
    res.valid = false;
    res.seconds = since(t0);
  };
  auto slim = std::make_unique<Slim>(U, U, T, n);
  double s = 0, ds = 0.05;
  auto last_report = t0;
  auto report = [&](const char* what, double e) {
    if (!opt.progress) return;
    if (since(last_report) < 1.0 && std::string(what) == "step") return;
    last_report = Clock::now();
    char buf[256];
    std::snprintf(buf, sizeof buf, "Ω: %s s=%.4f steps=%d tets=%ld energy=%.4g %.1fs", what, s,
                  res.steps, long(slim->T.rows()), e / slim->total_volume(), since(t0));
    opt.progress(buf);
  };

  // Relax the interior with the boundary held: SLIM + flip-free, energy-decreasing line search.
  auto relax = [&](int iterations) {
    MatrixXd D;
    double e = slim->energy(slim->X);
    const MatrixXd B = slim->X.topRows(n);
    for (int it = 0; it < iterations; ++it) {
      if (!slim->direction(B, D)) break;
      ++res.slim_iterations;
      double t = std::min(1.0, 0.8 * slim->max_step(D, 1.25));
      bool moved = false;
      for (int ls = 0; ls < 40; ++ls, t *= 0.5) {
        const MatrixXd Xn = slim->X + t * D;
        const double en = slim->energy(Xn);
        if (en <= e) {
          const double dec = e - en;
          slim->X = Xn;
          moved = dec > 1e-6 * e;
          e = en;
          break;
        }
      }
      if (!moved) break;
    }
    return e;
  };

  // Refine the worst tets: split the longest interior edge (rest space) of the top fraction.
  auto refine = [&]() {
    const std::vector<double> dens = slim->densities();
    std::vector<int> order(dens.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    const size_t k = std::max<size_t>(1, static_cast<size_t>(opt.refine_fraction * order.size()));
    std::partial_sort(order.begin(), order.begin() + std::min(k, order.size()), order.end(),
                      [&](int a, int b) { return dens[a] > dens[b]; });
    const MatrixXi& Tc = slim->T;
    detail::TetSplitter sp(Tc, std::vector<MatrixXd>{slim->rest_, slim->X});
    // Both halves of every tet around (a, b) must stay positive in rest and current space after
    // rounding the midpoint; an edge that fails is skipped (the next longer one is tried).
    auto splittable = [&](int a, int b) {
      const int e[2] = {a, b};
      const std::vector<int> around = sp.tets_with(e, 2);
      if (around.empty()) return false;
      for (int space = 0; space < 2; ++space) {
        const Vector3d m = 0.5 * (sp.position(space, a) + sp.position(space, b));
        for (int t : around)
          for (int replaced : {a, b}) {
            Vector3d p[4];
            for (int k = 0; k < 4; ++k) {
              const int v = sp.tet(t)[k];
              p[k] = v == replaced ? m : sp.position(space, v);
            }
            Matrix3d D;
            D << p[1] - p[0], p[2] - p[0], p[3] - p[0];
            if (!(D.determinant() > 0)) return false;
          }
      }
      return true;
    };
    long long done = 0;
    for (size_t i = 0; i < std::min(k, order.size()); ++i) {
      const int t = order[i];
      if (t >= sp.num_tets()) continue;
      // interior edges of the tet as it is now (earlier splits may have changed it), longest first
      std::vector<std::pair<double, std::pair<int, int>>> cand;
      const auto tv = sp.tet(t);
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b) {
          const int va = tv[a], vb = tv[b];
          if (va < n && vb < n) continue;  // surface edge (all boundary-boundary edges are)
          cand.push_back({-(sp.position(0, va) - sp.position(0, vb)).squaredNorm(), {va, vb}});
        }
      std::sort(cand.begin(), cand.end());
      for (const auto& c : cand)
        if (splittable(c.second.first, c.second.second)) {
          sp.split_edge(c.second.first, c.second.second);
          ++done;
          break;
        }
    }
    if (!done) return false;
    MatrixXd Xc = sp.positions(1), Rc = sp.positions(0);
    const MatrixXi Tn = sp.tets();
    // Midpoints keep tets positive up to rounding; refuse the round if rounding broke one.
    for (Index t = 0; t < Tn.rows(); ++t)
      if (!(edge_matrix(Xc, Tn, t).determinant() > 0) || !(edge_matrix(Rc, Tn, t).determinant() > 0))
        return false;
    res.refined_edges += done;
    ++res.refinements;
    slim = std::make_unique<Slim>(Rc, Xc, Tn, n);
    return true;
  };

  double energy = slim->energy(slim->X);
  std::vector<double> history;  // s after each step, for stall detection
  double s_mark = 0;  // s at the last advance of at least 1e-3 (res.last_advance_seconds)
  res.last_advance_seconds = since(t0);
  bool at_target = false;
  std::string why;
  // The end state first: when the tets with the boundary placed at V0 (interior as it is) are all
  // positive by exact orientation (the acceptance test at the end), that already is a valid map,
  // and walking the path to it only spends the budget (CGAL's fandisk_large: U_0 = V_0 up to
  // rounding, out of time at s = 0.41). Safe: the state is accepted by exactly the test the path's
  // end state must pass, then polished flip-free like it.
  {
    MatrixXd X = slim->X;
    X.topRows(n) = V0;
    const double e = count_nonpositive_tets(X, T) == 0 ? slim->energy(X) : kInf;
    if (std::isfinite(e)) {
      slim->X = std::move(X);
      s = 1;
      energy = e;
      at_target = true;
      res.path = "direct";
      if (opt.progress) opt.progress("Ω: the boundary at V_0 already gives positive tets (exact): taken at once (direct path)");
    }
  }
  while (!at_target) {
    if (since(t0) > deadline) {
      why = "time budget of " + std::to_string(opt.max_seconds) + " s exhausted";
      break;
    }
    if (res.steps >= opt.max_steps) {
      why = "step budget of " + std::to_string(opt.max_steps) + " exhausted";
      break;
    }
    ++res.steps;
    const double st = std::min(1.0, s + ds);
    MatrixXd D;
    if (!slim->direction(path.at(st), D)) {
      // Numerically singular proxy: refine the worst tets and retry, as for a stall.
      if (res.refinements < opt.max_refinements && refine()) {
        report("refined", energy);
        history.clear();
        energy = relax(2 * opt.relax_iterations);
        continue;
      }
      why = "the SLIM system could not be factored";
      break;
    }
    ++res.slim_iterations;
    const double tmax = slim->max_step(D, 1.25);
    double t = tmax > 1.0 / 0.8 ? 1.0 : std::min(1.0, 0.8 * tmax);
    MatrixXd Xn;
    double en = kInf;
    for (int ls = 0; ls < 40 && en == kInf; ++ls) {
      Xn = slim->X + t * D;
      if (t == 1.0) Xn.topRows(n) = path.at(st);  // land exactly on the target boundary
      en = slim->energy(Xn);
      if (en == kInf) t *= 0.5;
    }
    if (en == kInf) {
      t = 0;
    } else {
      slim->X = Xn;
      s = t == 1.0 ? st : s + t * (st - s);
      at_target = t == 1.0 && st >= 1.0;
    }
    ds = t == 1.0 ? std::min(0.5, ds * 1.5) : (t < 0.5 ? std::max(1e-4, ds * 0.6) : ds);
    energy = relax(opt.relax_iterations);
    report("step", energy);
    history.push_back(s);
    if (s - s_mark >= 1e-3) s_mark = s, res.last_advance_seconds = since(t0);
    const size_t w = 12;
    if (!at_target && history.size() > w && history.back() - history[history.size() - 1 - w] < 2e-3) {
      if (res.refinements >= opt.max_refinements) {
        why = "stalled at s = " + std::to_string(s) + " after " + std::to_string(res.refinements) +
              " refinements";
        break;
      }
      if (refine()) {
        report("refined", energy);
        history.clear();
        energy = relax(2 * opt.relax_iterations);
      } else {
        why = "stalled at s = " + std::to_string(s) + " and refinement was not possible";
        break;
      }
    }
  }
  res.reached = s;
  res.T = slim->T;
  res.TV = slim->X;
  res.energy = energy / slim->total_volume();
  if (at_target) {
    // Polish: more flip-free, energy-decreasing iterations at V0 lower the distortion where the
    // homotopy left it high (the worst tets are what the minimum dihedral angle sees).
    if (opt.polish_iterations > 0 && since(t0) < deadline) {
      energy = relax(opt.polish_iterations);
      res.energy = energy / slim->total_volume();
      res.TV = slim->X;
    }
    // The boundary is V0 by copy; confirm it and decide positivity exactly.
    res.TV.topRows(n) = V0;
    res.inverted = count_nonpositive_tets(res.TV, res.T);
    for (int round = 0; res.inverted && round < 20; ++round) {
      relax(opt.relax_iterations);
      res.TV = slim->X;
      res.TV.topRows(n) = V0;
      res.inverted = count_nonpositive_tets(res.TV, res.T);
    }
    if (!res.inverted) {
      res.valid = true;
      // Raise the smallest dihedral angles by moving free vertices (each move keeps its star
      // positive by exact orientation, so the map stays valid); the energy is re-measured.
      if (opt.dihedral_sweeps > 0) {
        ImproveDihedralOptions io;
        io.sweeps = opt.dihedral_sweeps;
        io.target_deg = opt.dihedral_target_deg;
        io.max_seconds = std::max(0.0, std::min(30.0, deadline - since(t0)));
        MatrixXd X = res.TV;
        const ImproveDihedralStats st = improve_dihedral_angles(X, res.T, n, io);
        res.min_dihedral_before_deg = st.min_before_deg;
        if (count_nonpositive_tets(X, res.T) == 0) {  // guaranteed; confirmed
          res.TV = X;
          res.min_dihedral_deg = st.min_after_deg;
          res.dihedral_moves = st.moves;
          const double e = slim->energy(X);
          if (std::isfinite(e)) res.energy = e / slim->total_volume();
        } else {
          res.min_dihedral_deg = st.min_before_deg;
        }
        if (opt.progress) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "Ω: smallest dihedral angle %.2f -> %.2f deg (%lld vertex moves, %.1fs)",
                        st.min_before_deg, res.min_dihedral_deg, res.dihedral_moves, st.seconds);
          opt.progress(buf);
        }
      }
      res.seconds = since(t0);
      report("done", slim->energy(res.TV));
      return;
    }
    why = std::to_string(res.inverted) + " tets are flat or inverted by exact orientation at V_0";
  }
  res.TV.topRows(n) = V0;
  res.inverted = count_nonpositive_tets(res.TV, res.T);
  fail("map_to_input: no locally injective map found: " + why + " (reached s = " +
              std::to_string(s) + ", " + std::to_string(res.inverted) +
              " tets inverted with the boundary at V_0)");
}

}  // namespace

std::string invalid_output_path(const std::string& out_path) {
  const size_t slash = out_path.find_last_of('/');
  const size_t dot = out_path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return out_path + ".invalid";
  return out_path.substr(0, dot) + ".invalid" + out_path.substr(dot);
}

MapToInputResult map_to_input(const MatrixXd& U_in, const MatrixXi& T_in, const MatrixXd& V0,
                              const MatrixXi& F, const MapToInputOptions& opt) {
  const auto t0 = Clock::now();
  MapToInputResult res;
  auto fail = [&](const std::string& why) {
    res.message = why;
    res.valid = false;
    res.seconds = since(t0);
    return res;
  };
  if (const std::string why = precheck(U_in, T_in, V0, F); !why.empty()) {
    res.TV = U_in;
    res.T = T_in;
    return fail("map_to_input: " + why);
  }
  const int n = static_cast<int>(V0.rows());
  // The best attempt when V_0 is refused before the homotopy: U_0's tets with the boundary at V_0.
  auto refuse = [&](const std::string& why) {
    res.TV = U_in;
    res.TV.topRows(n) = V0;
    res.T = T_in;
    res.inverted = count_nonpositive_tets(res.TV, res.T);
    return fail("map_to_input: no valid map exists: " + why +
                " (best attempt: U_0's tets with the boundary at V_0, " + std::to_string(res.inverted) + " inverted)");
  };
  // A point lies in as many positive tets of a mesh bounded by V0 as V0's winding number around
  // it, so where that number is negative no valid map exists: say so at once instead of spending
  // the budget (meshfix-vol I's exact check, which probes every region the surface bounds).
  if (opt.check_negative_winding) {
    try {
      const meshfix_vol::InputReport in = meshfix_vol::check_input(V0, F, /*allow_negative_winding=*/true);
      if (in.min_winding < 0) {
        char at[160];
        std::snprintf(at, sizeof at, "(%.9g, %.9g, %.9g)", in.min_winding_point(0), in.min_winding_point(1),
                      in.min_winding_point(2));
        return refuse("V_0 encloses a region of winding number " + std::to_string(in.min_winding) + " (at " + at +
                      ", " + std::to_string(in.negative_winding_faces) +
                      " faces next to such regions), and every point lies in as many positive tets as V_0's "
                      "winding number around it");
      }
    } catch (const meshfix_vol::InvalidInput&) {
      // Other defects of V0 as a surface (e.g. a zero-area face) do not decide the map's existence.
    }
  }
  if (opt.check_crumpled_vertices) {
    const std::vector<int> crumpled = meshfix_vol::crumpled_vertices(V0, F);
    if (!crumpled.empty()) {
      res.crumpled_vertices = crumpled;
      std::string list;
      for (size_t i = 0; i < crumpled.size() && i < 12; ++i) list += (i ? ", " : "") + std::to_string(crumpled[i]);
      if (crumpled.size() > 12) list += ", ... (" + std::to_string(crumpled.size() - 12) + " more)";
      return refuse("V_0 has " + std::to_string(crumpled.size()) +
                    (crumpled.size() == 1 ? " crumpled vertex (" : " crumpled vertices (") + list +
                    "): a vertex whose own faces overlap each other (the ring of its faces, seen from it, "
                    "crosses itself), which no locally injective map keeps as it is; --repair smooths "
                    "crumpled vertices next to intersecting pairs where it can");
    }
  }
  MatrixXd U = U_in;
  MatrixXi T = T_in;
  const BoundarySplitStats split = split_boundary_only_elements(U, T, n, F);
  res.boundary_only_tets = split.boundary_only_tets_before;
  res.split_edges = split.split_edges;
  res.split_faces = split.split_faces;
  if (split.nonpositive_pieces) {
    res.TV = U;
    res.T = T;
    return fail("map_to_input: splitting boundary-only tets made " +
                std::to_string(split.nonpositive_pieces) +
                " pieces flat in U_0 (near-degenerate input tets)");
  }
  // Automatic: the path whose boundary triangles degenerate least goes first (the straight one
  // when U_0 is close to V_0, the rotation-aware one when parts must turn far); if it fails, the
  // other one with the time left. The attempt that got further is kept when both fail.
  const MatrixXd U0b = U.topRows(n);
  std::vector<std::unique_ptr<BoundaryPath>> paths;
  if (opt.path != BoundaryPathKind::straight) paths.push_back(std::make_unique<BoundaryPath>(U0b, V0, F, true));
  if (opt.path != BoundaryPathKind::rotation_aware) paths.push_back(std::make_unique<BoundaryPath>(U0b, V0, F, false));
  if (paths.size() == 2) {
    const double q_rot = paths[0]->worst_area_ratio(F), q_straight = paths[1]->worst_area_ratio(F);
    if (opt.progress) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "Ω: worst triangle area ratio along the path: rotation-aware %.3g, straight %.3g",
                    q_rot, q_straight);
      opt.progress(buf);
    }
    if (q_straight >= q_rot) std::swap(paths[0], paths[1]);
  }
  MapToInputResult best = res;
  bool have_best = false;
  for (size_t k = 0; k < paths.size(); ++k) {
    const BoundaryPath& path = *paths[k];
    MapToInputResult attempt = res;
    attempt.path = path.rotation_aware() ? "rotation-aware" : "straight";
    const double deadline = k == 0 && paths.size() == 2 ? 0.6 * opt.max_seconds : opt.max_seconds;
    run_homotopy(U, T, V0, n, path, opt, t0, deadline, attempt);
    if (attempt.valid) return attempt;
    if (opt.progress) opt.progress("Ω: " + attempt.path + " path failed: " + attempt.message);
    if (!have_best || attempt.reached > best.reached) best = attempt, have_best = true;
    if (since(t0) > opt.max_seconds) break;
  }
  best.seconds = since(t0);
  return best;
}

}  // namespace meshfix_vol_map
