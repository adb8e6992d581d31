#include "qi_design/optimize_quasi_interpolator.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "qi_design/error_kernel.h"
#include "qi_design/objective.h"
#include "qi_design/shift_gain.h"
#include "qi_design/shift_response.h"
#include "symmetric_filter.h"

namespace qi_design {
namespace {

// The stability constraint's penalty (see the header).
constexpr int kPenaltyGrid = 32;
constexpr double kPenaltyWeight = 1e4, kPenaltyMargin = 5e-4, kExchangeMargin = 2.5e-4;
constexpr int kExchangeRounds = 4;
constexpr double kPenaltyAliasTo = 6, kPenaltyAliasMargin = 1e-3;

int support_of(const SearchOptions& o) { return o.support > 0 ? o.support : o.degree + 1; }

uint64_t splitmix64(uint64_t& s) {
  uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
double uniform(uint64_t& s, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(splitmix64(s) >> 11) * 0x1.0p-53;
}

// c_0 + 2 sum c_k cos(2 pi k w) > floor for every w (floor = 1e-9: strict positivity): exact for
// m <= 2 (a quadratic in cos), a 512-point grid otherwise.
bool positive_cosine_sum(const Eigen::VectorXd& t, double floor = 1e-9) {
  const int m = static_cast<int>(t.size() / 2);
  if (m == 0) return t[0] > floor;
  auto at_c = [&](double c) {  // m <= 2: e0 + 2 e1 c + 2 e2 (2c^2 - 1)
    return t[m] + 2 * t[m + 1] * c + (m == 2 ? 2 * t[m + 2] * (2 * c * c - 1) : 0.0);
  };
  if (m <= 2) {
    double mn = std::min(at_c(-1), at_c(1));
    if (m == 2 && t[m + 2] > 0) {
      const double c = -t[m + 1] / (4 * t[m + 2]);
      if (c > -1 && c < 1) mn = std::min(mn, at_c(c));
    }
    return mn > floor;
  }
  const std::vector<double> half = filter::half_taps<double>(t);
  for (int i = 0; i <= 512; ++i)
    if (filter::cosine_sum(half, 0.5 * i / 512) <= floor) return false;
  return true;
}

double distance(const QuasiInterpolator& a, const QuasiInterpolator& b) {
  if (a.pieces.size() != b.pieces.size()) return std::numeric_limits<double>::infinity();
  double d = (a.pieces - b.pieces).cwiseAbs().maxCoeff();
  auto taps = [&](const Eigen::VectorXd& p, const Eigen::VectorXd& q) {
    const int n = static_cast<int>(std::max(p.size(), q.size()));
    double m = 0;
    for (int i = 0; i < n; ++i) {
      const int ip = i - (n - static_cast<int>(p.size())) / 2, iq = i - (n - static_cast<int>(q.size())) / 2;
      const double vp = ip >= 0 && ip < p.size() ? p[ip] : 0, vq = iq >= 0 && iq < q.size() ? q[iq] : 0;
      m = std::max(m, std::fabs(vp - vq));
    }
    return m;
  };
  d = std::max(d, taps(a.ifir, b.ifir));
  return std::max(d, taps(a.fir, b.fir));
}

}  // namespace

QuasiInterpolator kernel_from_unknowns(const SearchOptions& o, const GeneratorSpace& s, const Eigen::VectorXd& x) {
  QuasiInterpolator k;
  k.name = o.name;
  k.degree = o.degree;
  k.support = support_of(o);
  k.pieces = s.pieces(x.head(s.dim()));
  if (o.ifir_half > 0) k.ifir = filter::full_taps(x, s.dim(), o.ifir_half);
  k.fir = o.fir_half > 0 ? filter::full_taps(x, s.dim() + o.ifir_half, o.fir_half) : Eigen::VectorXd::Ones(1);
  return k;
}

Eigen::VectorXd unknowns_from_kernel(const SearchOptions& o, const GeneratorSpace& s, const QuasiInterpolator& k) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(s.dim() + o.ifir_half + o.fir_half);
  x.head(s.dim()) = s.coordinates(k.pieces);
  const int m = static_cast<int>(k.ifir.size() / 2), r = static_cast<int>(k.fir.size() / 2);
  for (int i = 1; i <= o.ifir_half && i <= m; ++i) x[s.dim() + i - 1] = k.ifir[m + i];
  for (int i = 1; i <= o.fir_half && i <= r; ++i) x[s.dim() + o.ifir_half + i - 1] = k.fir[r + i];
  return x;
}

double search_objective(const SearchOptions& o, const GeneratorSpace& s, const QuadratureBasis& b,
                        const Eigen::VectorXd& x) {
  const QuasiInterpolator k = kernel_from_unknowns(o, s, x);
  if (k.ifir.size() > 0 && !positive_cosine_sum(k.ifir, std::max(1e-9, o.min_ifir)))
    return std::numeric_limits<double>::infinity();
  const ErrorKernel ek(k);
  double f = o.compounding_objective ? compounding_error(ek, o.compounding) : static_cast<double>(objective_F(ek, b));
  if (!std::isfinite(f)) return std::numeric_limits<double>::infinity();
  if (o.max_shift_gain > 0) {
    const ShiftResponse r(k);
    double g = shift_response_grid_max(r, kPenaltyGrid, kPenaltyGrid).gain;
    for (const auto& p : o.shift_points) g = std::max(g, r(p.first, p.second));
    double excess = std::max(0.0, g - (o.max_shift_gain - kPenaltyMargin));
    if (o.degree >= 2) {  // (3.24) inside the search too (see the header)
      double alias = 0;
      for (double w = kAliasingFrom; w <= kPenaltyAliasTo; w += w < 3 ? 1.0 / 64 : 1.0 / 32)
        alias = std::max(alias, std::fabs(static_cast<double>(ek.phi_qi_hat(w))));
      excess += std::max(0.0, alias - (kAliasingLimit - kPenaltyAliasMargin));
    }
    if (excess > 0) f *= 1 + kPenaltyWeight * excess;
  }
  return f;
}

std::vector<Eigen::VectorXd> search_starts(const SearchOptions& o, const GeneratorSpace& s) {
  std::vector<Eigen::VectorXd> starts;
  const int n = s.dim() + o.ifir_half + o.fir_half;
  for (int i = 0; i < o.starts; ++i) {
    uint64_t state = o.seed * 0x100000001B3ULL + static_cast<uint64_t>(i) * 0x9E3779B97F4A7C15ULL;
    Eigen::VectorXd x(n);
    for (int attempt = 0;; ++attempt) {
      if (attempt > 100000) throw std::runtime_error("cannot draw a feasible start (exclusion too wide?)");
      for (int c = 0; c < s.dim(); ++c) x[c] = uniform(state, -o.start_box, o.start_box);
      for (int c = 0; c < o.ifir_half; ++c) x[s.dim() + c] = c == 0 ? uniform(state, 0, 0.25) : uniform(state, -0.05, 0.05);
      for (int c = 0; c < o.fir_half; ++c) x[s.dim() + o.ifir_half + c] = uniform(state, -0.05, 0.05);
      const QuasiInterpolator k = kernel_from_unknowns(o, s, x);
      if (k.ifir.size() > 0 && !positive_cosine_sum(k.ifir, std::max(1e-9, o.min_ifir))) continue;
      bool near = false;
      for (const QuasiInterpolator& e : o.excluded) near = near || distance(k, e) < o.exclusion_radius;
      if (!near) break;
    }
    starts.push_back(x);
  }
  return starts;
}

Eigen::VectorXd project_generator(const SearchOptions& o, const GeneratorSpace& s, const QuadratureBasis& b,
                                  const Eigen::VectorXd& x) {
  const int n = s.dim();
  SearchOptions plain = o;
  plain.max_shift_gain = 0;
  Eigen::VectorXd y = x;
  y.head(n).setZero();  // expand about the B-spline origin: the min-norm solution stays near it
  auto F = [&](const Eigen::VectorXd& th) {
    y.head(n) = th;
    return search_objective(plain, s, b, y);
  };
  // F(theta) = F0 + g.theta + theta.H.theta / 2 exactly, so central differences of step h
  // recover g and H up to rounding.
  const double h = 0.0625;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const double f0 = F(zero);
  if (!std::isfinite(f0)) return x;
  Eigen::VectorXd g(n), fp(n), fm(n);
  Eigen::MatrixXd H(n, n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd t = zero;
    t[i] = h;
    fp[i] = F(t);
    t[i] = -h;
    fm[i] = F(t);
    g[i] = (fp[i] - fm[i]) / (2 * h);
    H(i, i) = (fp[i] - 2 * f0 + fm[i]) / (h * h);
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      Eigen::VectorXd t = zero;
      t[i] = t[j] = h;
      H(i, j) = H(j, i) = (F(t) - fp[i] - fp[j] + f0) / (h * h);
    }
  // H is positive semi-definite (E is a sum of squares); directions F does not see within the
  // band (eigenvalues below 1e-12 of the largest) are left at the origin.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
  const Eigen::VectorXd ev = es.eigenvalues();
  const double cut = 1e-12 * ev.cwiseAbs().maxCoeff();
  Eigen::VectorXd c = es.eigenvectors().transpose() * g;
  for (int i = 0; i < n; ++i) c[i] = ev[i] > cut ? -c[i] / ev[i] : 0.0;
  Eigen::VectorXd out = x;
  out.head(n) = es.eigenvectors() * c;
  return out;
}

std::vector<LocalOptimum> minimize_F(const SearchOptions& o, double d, const std::vector<Eigen::VectorXd>& extra) {
  if (!(d > 0 && d <= 0.5)) throw std::invalid_argument("bandwidth d must be in (0, 0.5]");
  const GeneratorSpace s = make_generator_space(o.degree, support_of(o), o.continuous);
  const QuadratureBasis b = make_quadrature_basis(o.degree, support_of(o), d);
  std::vector<Eigen::VectorXd> starts = search_starts(o, s);
  const int n_random = static_cast<int>(starts.size());
  starts.insert(starts.end(), extra.begin(), extra.end());
  for (const QuasiInterpolator& k : o.seeds) starts.push_back(unknowns_from_kernel(o, s, k));
  std::vector<LocalOptimum> result(starts.size());
  std::atomic<int> next{0};
  std::mutex mu;
  double best = std::numeric_limits<double>::infinity();
  int done = 0;
  auto worker = [&] {
    for (int i; (i = next++) < static_cast<int>(starts.size());) {
      SearchOptions local = o;  // this start's exchange points
      NelderMeadResult r;
      r.x = starts[i];
      int evaluations = 0;
      for (int round = 0;; ++round) {
        if (o.project_generator) {
          // Nelder-Mead over the taps only; the generator is the exact optimum for them.
          const int n = s.dim();
          Eigen::VectorXd full = r.x;
          auto inner = [&](Eigen::VectorXd& y) {
            y = project_generator(local, s, b, y);
            return search_objective(local, s, b, y);
          };
          auto g = [&](const Eigen::VectorXd& taps) {
            full.tail(taps.size()) = taps;
            return inner(full);
          };
          NelderMeadOptions nm = o.nelder_mead;
          nm.initial_step = 0.01;
          r = nelder_mead(g, r.x.tail(r.x.size() - n), nm);
          Eigen::VectorXd best_x = r.x;
          full.tail(best_x.size()) = best_x;
          r.f = inner(full);
          r.x = full;
        } else {
          r = nelder_mead([&](const Eigen::VectorXd& x) { return search_objective(local, s, b, x); }, r.x,
                          o.nelder_mead);
        }
        evaluations += r.evaluations;
        if (o.max_shift_gain <= 0 || !std::isfinite(r.f)) break;
        const QuasiInterpolator k = kernel_from_unknowns(o, s, r.x);
        const ShiftGain g = shift_gain(k);
        if (g.gain <= o.max_shift_gain - kExchangeMargin) break;
        if (round == kExchangeRounds) {
          if (g.gain > o.max_shift_gain) r.f = std::numeric_limits<double>::infinity();
          break;
        }
        local.shift_points.emplace_back(g.u, g.w);
      }
      LocalOptimum& lo = result[i];
      lo.x = r.x;
      lo.F = r.f;
      lo.kernel = kernel_from_unknowns(o, s, r.x);
      lo.kernel.d = d;
      lo.start = i < n_random ? i : -1;
      lo.evaluations = evaluations;
      std::lock_guard<std::mutex> lock(mu);
      best = std::min(best, r.f);
      ++done;
      if (o.progress) {
        char line[200];
        std::snprintf(line, sizeof line, "%s d=%.5f start %d/%zu: %s=%.9e (best %.9e), %d evaluations",
                      o.name.c_str(), d, done, starts.size(), o.compounding_objective ? "C" : "F", r.f, best, r.evaluations);
        o.progress(line);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, o.threads); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  std::stable_sort(result.begin(), result.end(), [](const LocalOptimum& a, const LocalOptimum& b) { return a.F < b.F; });
  return result;
}

DesignResult design_quasi_interpolator(const SearchOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  DesignResult res;
  std::vector<Eigen::VectorXd> extra;
  bool have = false;
  auto try_d = [&](double d) {
    const auto ts = std::chrono::steady_clock::now();
    std::vector<LocalOptimum> opt = minimize_F(o, d, extra);
    int reached = 0;  // starts that reached the best value (a multimodality report)
    for (const auto& l : opt) reached += l.F <= opt.front().F * (1 + 1e-7);
    for (const auto& l : opt) res.evaluations += l.evaluations;
    Admissibility a = check_admissibility(opt.front().kernel);
    if (o.max_shift_gain > 0 && !(shift_gain(opt.front().kernel).gain <= o.max_shift_gain)) a.admissible = false;
    res.steps.push_back({d, opt.front().F, a.admissible, a.overshoot_margin, a.aliasing_margin});
    if (o.progress) {
      char line[300];
      std::snprintf(line, sizeof line,
                    "%s d=%.5f: best %s=%.9e (reached by %d/%zu starts), %s (overshoot margin %.3e, aliasing "
                    "margin %.3e), %.1f s",
                    o.name.c_str(), d, o.compounding_objective ? "C" : "F", opt.front().F, reached, opt.size(), a.admissible ? "admissible" : "NOT admissible",
                    a.overshoot_margin, a.aliasing_margin,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count());
      o.progress(line);
    }
    extra.clear();
    for (size_t i = 0; i < opt.size() && i < 4; ++i) extra.push_back(opt[i].x);  // warm starts
    if (a.admissible) {
      res.kernel = opt.front().kernel;
      res.F = opt.front().F;
      res.admissibility = a;
      res.optima_at_d = opt;
      have = true;
    }
    return a.admissible;
  };
  if (!try_d(o.d_max) && !o.compounding_objective) {
    double lo = 0, hi = o.d_max;
    for (int i = 0; i < o.bisection_steps; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (try_d(mid)) lo = mid;
      else hi = mid;
    }
  }
  if (!have) {
    const DesignStep& last = res.steps.back();
    char why[200];
    std::snprintf(why, sizeof why, " (at the smallest tested d = %.5f: overshoot margin %.3e, aliasing margin %.3e)",
                  last.d, last.overshoot_margin, last.aliasing_margin);
    throw std::runtime_error(o.name + ": no admissible optimum found for any tested d" + why);
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace qi_design
