#include "qi_design/optimize_quasi_interpolator.h"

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

namespace qi_design {
namespace {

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

Eigen::VectorXd full_taps(const Eigen::VectorXd& x, int offset, int half) {
  Eigen::VectorXd t(2 * half + 1);
  double sum = 0;
  for (int k = 1; k <= half; ++k) t[half + k] = t[half - k] = x[offset + k - 1], sum += x[offset + k - 1];
  t[half] = 1 - 2 * sum;
  return t;
}

// Strict positivity of c_0 + 2 sum c_k cos(2 pi k w): exact for m <= 2 (a quadratic in cos),
// a 512-point grid with a 1e-9 margin otherwise.
bool positive_cosine_sum(const Eigen::VectorXd& t) {
  const int m = static_cast<int>(t.size() / 2);
  if (m == 0) return t[0] > 0;
  auto at_c = [&](double c) {  // m <= 2: e0 + 2 e1 c + 2 e2 (2c^2 - 1)
    return t[m] + 2 * t[m + 1] * c + (m == 2 ? 2 * t[m + 2] * (2 * c * c - 1) : 0.0);
  };
  if (m <= 2) {
    double mn = std::min(at_c(-1), at_c(1));
    if (m == 2 && t[m + 2] > 0) {
      const double c = -t[m + 1] / (4 * t[m + 2]);
      if (c > -1 && c < 1) mn = std::min(mn, at_c(c));
    }
    return mn > 1e-9;
  }
  for (int i = 0; i <= 512; ++i) {
    const double w = 0.5 * i / 512;
    double v = t[m];
    for (int k = 1; k <= m; ++k) v += 2 * t[m + k] * std::cos(2 * M_PI * k * w);
    if (v <= 1e-9) return false;
  }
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
  if (o.ifir_half > 0) k.ifir = full_taps(x, s.dim(), o.ifir_half);
  k.fir = o.fir_half > 0 ? full_taps(x, s.dim() + o.ifir_half, o.fir_half) : Eigen::VectorXd::Ones(1);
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
  if (k.ifir.size() > 0 && !positive_cosine_sum(k.ifir)) return std::numeric_limits<double>::infinity();
  const ErrorKernel ek(k);
  const double f = static_cast<double>(objective_F(ek, b));
  return std::isfinite(f) ? f : std::numeric_limits<double>::infinity();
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
      if (k.ifir.size() > 0 && !positive_cosine_sum(k.ifir)) continue;
      bool near = false;
      for (const QuasiInterpolator& e : o.excluded) near = near || distance(k, e) < o.exclusion_radius;
      if (!near) break;
    }
    starts.push_back(x);
  }
  return starts;
}

std::vector<LocalOptimum> minimize_F(const SearchOptions& o, double d, const std::vector<Eigen::VectorXd>& extra) {
  if (!(d > 0 && d <= 0.5)) throw std::invalid_argument("bandwidth d must be in (0, 0.5]");
  const GeneratorSpace s = make_generator_space(o.degree, support_of(o), o.continuous);
  const QuadratureBasis b = make_quadrature_basis(o.degree, support_of(o), d);
  std::vector<Eigen::VectorXd> starts = search_starts(o, s);
  const int n_random = static_cast<int>(starts.size());
  starts.insert(starts.end(), extra.begin(), extra.end());
  std::vector<LocalOptimum> result(starts.size());
  std::atomic<int> next{0};
  std::mutex mu;
  double best = std::numeric_limits<double>::infinity();
  int done = 0;
  auto worker = [&] {
    for (int i; (i = next++) < static_cast<int>(starts.size());) {
      const NelderMeadResult r = nelder_mead(
          [&](const Eigen::VectorXd& x) { return search_objective(o, s, b, x); }, starts[i], o.nelder_mead);
      LocalOptimum& lo = result[i];
      lo.x = r.x;
      lo.F = r.f;
      lo.kernel = kernel_from_unknowns(o, s, r.x);
      lo.kernel.d = d;
      lo.start = i < n_random ? i : -1;
      lo.evaluations = r.evaluations;
      std::lock_guard<std::mutex> lock(mu);
      best = std::min(best, r.f);
      ++done;
      if (o.progress) {
        char line[200];
        std::snprintf(line, sizeof line, "%s d=%.5f start %d/%zu: F=%.9e (best %.9e), %d evaluations",
                      o.name.c_str(), d, done, starts.size(), r.f, best, r.evaluations);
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
    const Admissibility a = check_admissibility(opt.front().kernel);
    res.steps.push_back({d, opt.front().F, a.admissible, a.overshoot_margin, a.aliasing_margin});
    if (o.progress) {
      char line[300];
      std::snprintf(line, sizeof line,
                    "%s d=%.5f: best F=%.9e (reached by %d/%zu starts), %s (overshoot margin %.3e, aliasing "
                    "margin %.3e), %.1f s",
                    o.name.c_str(), d, opt.front().F, reached, opt.size(), a.admissible ? "admissible" : "NOT admissible",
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
  if (!try_d(0.5)) {
    double lo = 0, hi = 0.5;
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
