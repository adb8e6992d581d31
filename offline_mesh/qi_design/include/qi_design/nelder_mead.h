// Nelder-Mead simplex minimization (Nelder & Mead 1965; the method the thesis used), with the
// standard coefficients (reflection 1, expansion 2, contraction 1/2, shrink 1/2) and restarts
// from the best vertex until a restart no longer improves (this cures the simplex collapse that
// makes plain Nelder-Mead stop short). f may return +inf for infeasible points.
#pragma once

#include <Eigen/Core>
#include <functional>

namespace qi_design {

struct NelderMeadOptions {
  double initial_step = 0.05;   // simplex edge along each coordinate
  double f_tolerance = 1e-13;   // relative spread of f over the simplex
  double x_tolerance = 1e-10;   // simplex diameter
  int max_evaluations = 20000;
  int max_restarts = 4;
};

struct NelderMeadResult {
  Eigen::VectorXd x;
  double f = 0;
  int evaluations = 0;
};

NelderMeadResult nelder_mead(const std::function<double(const Eigen::VectorXd&)>& f,
                             const Eigen::VectorXd& x0, const NelderMeadOptions& options = {});

}  // namespace qi_design
