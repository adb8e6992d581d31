#include "qi_design/optimize_stable_measured.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "qi_design/admissibility.h"
#include "qi_design/generator_space.h"
#include "qi_design/nelder_mead.h"
#include "qi_design/stable_prefilter.h"

namespace qi_design {

MeasuredSearchResult optimize_stable_measured(const std::vector<QuasiInterpolator>& starts,
                                              const std::function<double(const QuasiInterpolator&)>& objective,
                                              const MeasuredSearchOptions& o) {
  if (starts.empty()) throw std::invalid_argument("optimize_stable_measured: no start");
  const QuasiInterpolator& first = starts.front();
  const GeneratorSpace s = make_generator_space(first.degree, first.support, o.continuous);
  auto candidate = [&](const Eigen::VectorXd& theta, QuasiInterpolator* out) {
    QuasiInterpolator k = first;
    k.pieces = s.pieces(theta);
    const StablePrefilterFit fit = fit_stable_prefilter(k, o.ifir_half, o.fir_half, o.cap, 0.45, 1e-4, o.max_prefilter_gain);
    if (!fit.ok || !check_admissibility(fit.kernel).admissible) return false;
    *out = fit.kernel;
    return true;
  };
  MeasuredSearchResult best;
  best.objective = std::numeric_limits<double>::infinity();
  double best_start = std::numeric_limits<double>::infinity();
  for (size_t si = 0; si < starts.size(); ++si) {
    const Eigen::VectorXd theta0 = s.coordinates(starts[si].pieces);
    double start_value = std::numeric_limits<double>::infinity(), run_best = start_value;
    int calls = 0;
    QuasiInterpolator run_kernel;
    auto f = [&](const Eigen::VectorXd& theta) {
      QuasiInterpolator k;
      if (!candidate(theta, &k)) return std::numeric_limits<double>::infinity();
      const double v = objective(k);
      if (calls++ == 0) start_value = v;
      if (v < run_best) {
        run_best = v, run_kernel = k;
        if (o.progress) {
          char line[200];
          std::snprintf(line, sizeof line, "%s stage 3 start %zu/%zu: call %d, objective %.4f (start %.4f)",
                        first.name.c_str(), si + 1, starts.size(), calls, v, start_value);
          o.progress(line);
        }
      }
      return v;
    };
    NelderMeadOptions nm;
    nm.initial_step = o.initial_step;
    nm.max_evaluations = o.evaluations;
    nm.max_restarts = 0;
    nm.f_tolerance = 1e-9;
    nelder_mead(f, theta0, nm);
    best.evaluations += calls;
    best_start = std::min(best_start, start_value);
    if (run_best < best.objective) best.objective = run_best, best.kernel = run_kernel;
  }
  if (!std::isfinite(best.objective))
    throw std::runtime_error(first.name + ": stage 3 found no generator whose stable prefilter fits");
  best.start_objective = best_start;
  return best;
}

}  // namespace qi_design
