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
//
// Stability constraint (max_shift_gain > 0). The objective becomes F * (1 + 1e4 * excess), an
// exact penalty, where excess = max(0, g - target), target = max_shift_gain - 5e-4 and g is
// max |H| (shift_response.h) on a grid of 33 x 33 points of (u, w) in [0,1] x [0,1/2] plus the
// start's exchange points. After each start's Nelder-Mead, shift_gain() (256 x 128 grid and
// refinement) is checked; where it exceeds max_shift_gain - 2.5e-4 its arg max joins the
// exchange points and Nelder-Mead resumes (at most 4 rounds). A start whose optimum still
// violates max_shift_gain counts as F = +inf. The bisection treats a gain above max_shift_gain
// as inadmissible; certify_shift_gain.h proves the final kernel's bound on the continuum.
// For N >= 2 the aliasing condition (3.24) is penalized the same way (max |phi_qi^| on
// w in [3/4, 6], steps 1/64 then 1/32, against 0.025 - 1e-3): the stability constraint pushes the
// unconstrained optimum's energy beyond 3/4 (a stable quadratic at the thesis's d = 0.339 had
// |phi_qi^| = 0.049 there), so checking (3.24) only afterwards left just d <= 0.21 admissible.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "qi_design/admissibility.h"
#include "qi_design/compounding_error.h"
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
  int bisection_steps = 9;  // d resolution d_max / 2^steps
  double d_max = 0.5;       // the bisection's upper end (tried first)
  // Variable projection: for fixed taps F is a convex quadratic in theta (E is a sum of squares
  // of functions linear in the pieces), so Nelder-Mead runs over the taps only and theta is that
  // quadratic's exact minimizer (project_generator). For the quartic and quintic, whose 11 and
  // 15 generator coordinates defeat a joint Nelder-Mead (different starts end 10x apart).
  bool project_generator = false;
  // > 0: the IFIR must satisfy e^(w) > min_ifir for every w (a prefilter gain <= 1 / min_ifir)
  // instead of only e^ > 0. Unconstrained, the quartic's and quintic's optima push e^(1/2) to 0.03
  // and 0.007 (gains 31 and 150 at Nyquist: poles at modulus ~0.95, an inverse too long for the
  // engine's streaming prefilter and no int16 headroom); 1/8 is the cubic's class (gain 7.4).
  double min_ifir = 0;
  // Kernels added as starts at every bandwidth (the stable search starts from its
  // unconstrained twin too: the nearest feasible point of a barely unstable optimum is close to it).
  std::vector<QuasiInterpolator> seeds;
  // > 0: the stability constraint shift_gain <= max_shift_gain (section 3.5.1; the "-stable"
  // kernels). See "Stability constraint" above.
  double max_shift_gain = 0;
  // (u, w) points where |H| is evaluated in addition to the objective's grid (the exchange set;
  // grown per start by minimize_F).
  std::vector<std::pair<double, double>> shift_points;
  // true: minimize the compounding model C_n (compounding_error.h) instead of F(d), the
  // "-stable" kernels' objective; d then only names the bandwidth at which F(d) is reported, no
  // bisection runs (C_n does not depend on d) and LocalOptimum::F holds C_n.
  bool compounding_objective = false;
  CompoundingModel compounding;
  std::function<void(const std::string&)> progress;  // called with one line per event
};

struct LocalOptimum {
  QuasiInterpolator kernel;
  Eigen::VectorXd x;
  double F = 0;          // the objective's value: F(d), or C_n with compounding_objective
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

// x with theta replaced by the minimizer of F(d) for x's taps (F's gradient and Hessian in theta
// from central differences, exact for a quadratic; eigen-directions F does not see stay at the
// B-spline). Ignores the stability constraint.
Eigen::VectorXd project_generator(const SearchOptions& o, const GeneratorSpace& s, const struct QuadratureBasis& b,
                                  const Eigen::VectorXd& x);

// F(d) at x (+inf when the IFIR is not positive), the function Nelder-Mead minimizes.
double search_objective(const SearchOptions& o, const GeneratorSpace& s, const struct QuadratureBasis& b,
                        const Eigen::VectorXd& x);

// The deterministic start points (before the search itself).
std::vector<Eigen::VectorXd> search_starts(const SearchOptions& o, const GeneratorSpace& s);

// Multi-start minimization of F(d) at fixed d; all local optima, best first.
std::vector<LocalOptimum> minimize_F(const SearchOptions& o, double d,
                                     const std::vector<Eigen::VectorXd>& extra_starts = {});

// Binary search for the largest admissible d in (0, d_max] (first tries d = d_max). Throws std::runtime_error
// when no tested d is admissible.
DesignResult design_quasi_interpolator(const SearchOptions& o);

}  // namespace qi_design
