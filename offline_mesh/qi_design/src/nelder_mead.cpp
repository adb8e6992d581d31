#include "qi_design/nelder_mead.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace qi_design {
namespace {

NelderMeadResult one_run(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x0,
                         const NelderMeadOptions& o, int budget) {
  const int n = static_cast<int>(x0.size());
  std::vector<Eigen::VectorXd> x(n + 1, x0);
  std::vector<double> fx(n + 1);
  int evals = 0;
  auto eval = [&](const Eigen::VectorXd& p) {
    ++evals;
    const double v = f(p);
    return std::isnan(v) ? std::numeric_limits<double>::infinity() : v;
  };
  for (int i = 0; i < n; ++i) x[i + 1][i] += o.initial_step;
  for (int i = 0; i <= n; ++i) fx[i] = eval(x[i]);
  std::vector<int> idx(n + 1);
  while (evals < budget) {
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    const int best = idx[0], worst = idx[n], second = idx[n - 1];
    double diam = 0;
    for (int i = 1; i <= n; ++i) diam = std::max(diam, (x[idx[i]] - x[best]).cwiseAbs().maxCoeff());
    if (std::isfinite(fx[worst]) &&
        std::fabs(fx[worst] - fx[best]) <= o.f_tolerance * (std::fabs(fx[best]) + 1e-300) &&
        diam <= o.x_tolerance * 1e3)
      break;
    if (diam <= o.x_tolerance) break;
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) c += x[idx[i]];
    c /= n;
    const Eigen::VectorXd xr = c + (c - x[worst]);
    const double fr = eval(xr);
    if (fr < fx[best]) {
      const Eigen::VectorXd xe = c + 2 * (c - x[worst]);
      const double fe = eval(xe);
      if (fe < fr) x[worst] = xe, fx[worst] = fe;
      else x[worst] = xr, fx[worst] = fr;
    } else if (fr < fx[second]) {
      x[worst] = xr, fx[worst] = fr;
    } else {
      const bool outside = fr < fx[worst];
      const Eigen::VectorXd xc = outside ? Eigen::VectorXd(c + 0.5 * (xr - c)) : Eigen::VectorXd(c + 0.5 * (x[worst] - c));
      const double fc = eval(xc);
      if (fc < std::min(fr, fx[worst])) {
        x[worst] = xc, fx[worst] = fc;
      } else {
        for (int i = 1; i <= n; ++i) {
          x[idx[i]] = x[best] + 0.5 * (x[idx[i]] - x[best]);
          fx[idx[i]] = eval(x[idx[i]]);
        }
      }
    }
  }
  const int b = static_cast<int>(std::min_element(fx.begin(), fx.end()) - fx.begin());
  return {x[b], fx[b], evals};
}

}  // namespace

NelderMeadResult nelder_mead(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x0,
                             const NelderMeadOptions& o) {
  NelderMeadResult r = one_run(f, x0, o, o.max_evaluations);
  NelderMeadOptions ro = o;
  for (int k = 0; k < o.max_restarts && r.evaluations < o.max_evaluations; ++k) {
    ro.initial_step = std::max(o.x_tolerance * 100, 0.1 * o.initial_step);
    const NelderMeadResult s = one_run(f, r.x, ro, o.max_evaluations - r.evaluations);
    const bool improved = s.f < r.f - 1e-15 * std::fabs(r.f);
    r.evaluations += s.evaluations;
    if (s.f < r.f) r.x = s.x, r.f = s.f;
    if (!improved) break;
  }
  return r;
}

}  // namespace qi_design
