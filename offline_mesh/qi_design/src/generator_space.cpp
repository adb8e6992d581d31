#include "qi_design/generator_space.h"

#include <Eigen/Dense>
#include <stdexcept>
#include <vector>

#include "polynomial.h"
#include "qi_design/baseline_kernels.h"

namespace qi_design {
namespace {

// Rows C and right-hand side r of the linear constraints C p = r.
void constraints(int N, int W, bool continuous, bool symmetric, Eigen::MatrixXd* C, Eigen::VectorXd* r) {
  const int n = W * (N + 1);
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> rhs;
  // Symmetry: coefficient l of piece_j(u) - piece_{W-1-j}(1 - u).
  for (int j = 0; j < W && symmetric; ++j)
    for (int l = 0; l <= N; ++l) {
      Eigen::VectorXd row = Eigen::VectorXd::Zero(n);
      row[j * (N + 1) + l] += 1;
      for (int i = l; i <= N; ++i)
        row[(W - 1 - j) * (N + 1) + i] -= poly::binomial(i, l) * ((l % 2) ? -1.0 : 1.0);
      rows.push_back(row);
      rhs.push_back(0);
    }
  // Partition of unity with constant 1: coefficient l of sum_j piece_j equals [l == 0].
  for (int l = 0; l <= N; ++l) {
    Eigen::VectorXd row = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < W; ++j) row[j * (N + 1) + l] = 1;
    rows.push_back(row);
    rhs.push_back(l == 0 ? 1 : 0);
  }
  if (continuous)  // piece_{j-1}(1) = piece_j(0), and 0 at both ends
    for (int j = 0; j <= W; ++j) {
      Eigen::VectorXd row = Eigen::VectorXd::Zero(n);
      if (j < W) row[j * (N + 1)] += 1;
      if (j > 0)
        for (int i = 0; i <= N; ++i) row[(j - 1) * (N + 1) + i] -= 1;
      rows.push_back(row);
      rhs.push_back(0);
    }
  C->resize(static_cast<int>(rows.size()), n);
  r->resize(static_cast<int>(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) C->row(static_cast<int>(i)) = rows[i].transpose(), (*r)[i] = rhs[i];
}

}  // namespace

GeneratorSpace make_generator_space(int degree, int support, bool continuous, bool symmetric) {
  if (degree < 0 || degree > 7 || support < degree + 1 || support > 9)
    throw std::invalid_argument("generator space needs 0 <= N <= 7 and N + 1 <= W <= 9");
  Eigen::MatrixXd C;
  Eigen::VectorXd r;
  constraints(degree, support, continuous, symmetric, &C, &r);
  GeneratorSpace s;
  s.degree = degree;
  s.support = support;
  // Origin: the B-spline of degree N (its support is N + 1; a wider W gets it centred through a
  // least-squares particular solution instead).
  if (support == degree + 1 && (!continuous || degree >= 1)) {
    s.origin = bspline_kernel(degree).pieces;
  } else {
    s.origin = C.completeOrthogonalDecomposition().solve(r);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeFullV);
  const double tol = 1e-10 * svd.singularValues()(0);
  int rank = 0;
  for (int i = 0; i < svd.singularValues().size(); ++i) rank += svd.singularValues()(i) > tol;
  s.basis = svd.matrixV().rightCols(C.cols() - rank);
  if ((C * s.origin - r).cwiseAbs().maxCoeff() > 1e-12)
    throw std::logic_error("generator space: origin violates the constraints");
  return s;
}

double generator_constraint_residual(int degree, int support, const Eigen::VectorXd& pieces, bool continuous) {
  Eigen::MatrixXd C;
  Eigen::VectorXd r;
  constraints(degree, support, continuous, true, &C, &r);
  return (C * pieces - r).cwiseAbs().maxCoeff();
}

}  // namespace qi_design
