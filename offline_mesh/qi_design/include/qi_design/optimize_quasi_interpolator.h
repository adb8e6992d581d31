// The thesis's optimization (section 3.4): for a degree N, minimize F(d) (objective.h) over the
// generator space (generator_space.h) and the free prefilter taps, then binary-search the largest
// d in [0, 1/2] whose optimum is admissible (admissibility.h).
//
// Unknowns x = [theta (generator coordinates); e_1..e_m (IFIR); d_1..d_r (FIR)], with
// e_0 = 1 - 2 sum e_k and d_0 = 1 - 2 sum d_k (unit scale (3.14)). m = 2, r = 0 is the thesis's
// width-5 IFIR; m = 0 gives a pure FIR, m, r > 0 a FIR-IFIR. Points whose IFIR is not strictly
// positive on the unit circle are infeasible (+inf).
//
// Global search: deterministic multi-start Nelder-Mead. Start s draws theta uniformly in
// [-start_box, start_box]^dim (theta = 0 is the B-spline), e_1 in [0, 1/4], the other taps in
// [-1/20, 1/20], from a splitmix64 stream seeded by (seed, s), redrawing unstable starts and
// starts within exclusion_radius (max norm over pieces and taps) of any excluded point. Starts run
// on `threads` threads; each is independent, so results do not depend on scheduling. During
// the bisection the optima of the previous bandwidth are added as extra starts.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "qi_design/admissibility.h"
#include "qi_design/generator_space.h"
#include "qi_design/nelder_mead.h"
#include "qi_design/quasi_interpolator.h"

namespace qi_design {

struct SearchOptions {
  std::string name = "optimized";
  int degree = 2;
  int support = 0;       // 0: N + 1 (the thesis's choice)
  int ifir_half = 2;     // m: IFIR taps e_{-m}..e_m
  int fir_half = 0;      // r: FIR taps d_{-r}..d_r
  bool continuous = false;
  int starts = 40;
  uint64_t seed = 20150601;
  double start_box = 0.5;
  int threads = 2;
  NelderMeadOptions nelder_mead;
  std::vector<QuasiInterpolator> excluded;  // starts near these are redrawn
  double exclusion_radius = 0.05;
  int bisection_steps = 9;  // d resolution 0.5 / 2^steps
  std::function<void(const std::string&)> progress;  // called with one line per event
};

struct LocalOptimum {
  QuasiInterpolator kernel;
  Eigen::VectorXd x;
  double F = 0;
  int start = -1;        // index of the start (-1: an extra start)
  int evaluations = 0;
};

struct DesignStep {
  double d = 0;
  double F = 0;
  bool admissible = false;
  double overshoot_margin = 0, aliasing_margin = 0;
};

struct DesignResult {
  QuasiInterpolator kernel;  // kernel.d is the bandwidth found
  double F = 0;
  Admissibility admissibility;
  std::vector<DesignStep> steps;
  std::vector<LocalOptimum> optima_at_d;  // all local optima at the final d, best first
  double seconds = 0;
  long evaluations = 0;
};

// Maps the unknowns to a kernel, and back (taps beyond the shape are ignored).
QuasiInterpolator kernel_from_unknowns(const SearchOptions& o, const GeneratorSpace& s, const Eigen::VectorXd& x);
Eigen::VectorXd unknowns_from_kernel(const SearchOptions& o, const GeneratorSpace& s, const QuasiInterpolator& k);

// F(d) at x (+inf when the IFIR is not positive), the function Nelder-Mead minimizes.
double search_objective(const SearchOptions& o, const GeneratorSpace& s, const struct QuadratureBasis& b,
                        const Eigen::VectorXd& x);

// The deterministic start points (before the search itself).
std::vector<Eigen::VectorXd> search_starts(const SearchOptions& o, const GeneratorSpace& s);

// Multi-start minimization of F(d) at fixed d; all local optima, best first.
std::vector<LocalOptimum> minimize_F(const SearchOptions& o, double d,
                                     const std::vector<Eigen::VectorXd>& extra_starts = {});

// Binary search for the largest admissible d (first tries d = 1/2). Throws std::runtime_error
// when no tested d is admissible.
DesignResult design_quasi_interpolator(const SearchOptions& o);

}  // namespace qi_design
