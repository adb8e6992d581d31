// Eigen is really there and its sparse Cholesky works: solve the 1D Dirichlet problem -u'' = 2 on
// (0, 1), u(0) = u(1) = 0, whose exact solution u = x(1 - x) the 3-point stencil reproduces exactly
// at the nodes (the stencil is exact for quadratics).
#include <doctest/doctest.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <vector>

TEST_CASE("Eigen SimplicialLDLT solves a Laplacian exactly for a quadratic solution") {
  const int n = 199;  // interior nodes
  const double h = 1.0 / (n + 1);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.0 / (h * h));
    if (i > 0) t.emplace_back(i, i - 1, -1.0 / (h * h));
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.0 / (h * h));
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  REQUIRE(solver.info() == Eigen::Success);
  const Eigen::VectorXd u = solver.solve(Eigen::VectorXd::Constant(n, 2.0));
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const double x = (i + 1) * h;
    worst = std::max(worst, std::abs(u[i] - x * (1 - x)));
  }
  CHECK(worst < 1e-10);
}
