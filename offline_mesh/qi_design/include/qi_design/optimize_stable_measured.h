// Stage 3 of the "-stable" kernels (docs/qi_design.md, "Stage 3"): Nelder-Mead over the generator
// alone, each generator given the largest prefilter it allows under the stability bound
// (fit_stable_prefilter, stable_prefilter.h), minimizing a measured objective supplied by the
// caller (qi-design passes minus the mean PSNR of 30 compounded 12-degree rotations of training
// images that the quality bench does not use).
//
// Why the generator alone: a joint search over generator and taps starts on the constraint's
// boundary, where Nelder-Mead barely moves (125 evaluations from the stage-2 cubic gained 0.01 dB
// of the penalized objective on the training images); with the prefilter projected, every
// generator is feasible with its best prefilter and the search moves freely (150 evaluations
// gained 0.4 dB).
//
// A candidate counts as +inf when its prefilter fit misses the bound, its IFIR is not strictly
// positive, or it is not admissible (admissibility.h). Each start is one Nelder-Mead pass (no
// restarts) with a budget of about `evaluations` points, infeasible ones included; the best start
// wins. Deterministic: the objective is called serially, so the caller may use threads inside it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "qi_design/quasi_interpolator.h"

namespace qi_design {

struct MeasuredSearchOptions {
  int ifir_half = 2, fir_half = 2;  // the prefilter's shape (width-5 IFIR and FIR)
  bool continuous = false;          // the generator space's regularity (generator_space.h)
  double cap = 1.0005;              // the fit's bound: kStableShiftGain minus the search margin
  // |q^| <= 7.9: the engine's fixed-point prefilter keeps 13 working bits for line gains (the l1
  // norm of q's impulse response, >= max |q^|) up to 8.01 (stable_prefilter.h), and below 7.95 a
  // second coefficient bit; 0.11 of margin.
  double max_prefilter_gain = 7.9;
  int evaluations = 150;            // objective calls per start
  double initial_step = 0.1;        // Nelder-Mead simplex edge in generator coordinates
  std::function<void(const std::string&)> progress;
};

struct MeasuredSearchResult {
  QuasiInterpolator kernel;
  double objective = 0;       // the objective at kernel
  double start_objective = 0; // the best start's objective before the search
  int evaluations = 0;        // objective calls in all starts
};

// starts: kernels whose generators start the search (their taps are ignored; name, degree, support
// and d of starts[0] are kept). Throws std::runtime_error when no start has a feasible prefilter.
MeasuredSearchResult optimize_stable_measured(const std::vector<QuasiInterpolator>& starts,
                                              const std::function<double(const QuasiInterpolator&)>& objective,
                                              const MeasuredSearchOptions& o = {});

}  // namespace qi_design
