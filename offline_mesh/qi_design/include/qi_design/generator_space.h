// The search space of the generator: phi in {N, W, R = -1, L = 1} (thesis Theorem III.2 with the
// section 3.4 choices), symmetric, integral 1. Instead of Blu et al.'s basis (3.10), whose
// gamma distributions the thesis does not define, qi-design uses the equivalent complete
// description as piecewise polynomials: degree N on W unit intervals with knots at the integers
// of z = x + W/2, support [0, W), and
//   - partition of unity: sum_j piece_j(u) is constant (L = 1: constants are reproduced), which
//     removes N dimensions: 3, 7, 13 remain for N = 1, 2, 3 with W = N + 1, the dimensions of
//     Blu's parametrization;
//   - symmetry phi(-x) = phi(x): piece_j(u) = piece_{W-1-j}(1 - u);
//   - normalization: the constant is 1 (= integral phi), so E(0) = 0 holds identically (3.15).
// The feasible set is the affine space pieces = origin + basis * theta with the centred B-spline
// beta^N as origin and an orthonormal basis of the constraints' null space (SVD), so theta = 0 is
// the B-spline and Nelder-Mead steps are isotropic in coefficient space. Optionally the
// generator can be required continuous (regularity R = 0).
#pragma once

#include <Eigen/Core>

namespace qi_design {

struct GeneratorSpace {
  int degree = 0, support = 0;
  Eigen::VectorXd origin;  // W(N+1)
  Eigen::MatrixXd basis;   // W(N+1) x dim, orthonormal columns
  int dim() const { return static_cast<int>(basis.cols()); }
  Eigen::VectorXd pieces(const Eigen::VectorXd& theta) const { return origin + basis * theta; }
  // Least-squares coordinates of given pieces (exact when they lie in the space).
  Eigen::VectorXd coordinates(const Eigen::VectorXd& pieces) const { return basis.transpose() * (pieces - origin); }
};

// symmetric = false drops the symmetry constraints (to count Blu's dimensions).
GeneratorSpace make_generator_space(int degree, int support, bool continuous = false, bool symmetric = true);

// Residual of the constraints (max abs) for arbitrary pieces: 0 for members of the space.
double generator_constraint_residual(int degree, int support, const Eigen::VectorXd& pieces,
                                     bool continuous = false);

}  // namespace qi_design
