#include "qi_design/objective.h"

#include <cmath>
#include <map>
#include <mutex>

namespace qi_design {

void gauss_legendre_unit(int n, std::vector<long double>* nodes, std::vector<long double>* weights) {
  const long double pi = 3.141592653589793238462643383279502884L;
  nodes->assign(n, 0);
  weights->assign(n, 0);
  for (int i = 0; i < n; ++i) {
    long double x = std::cos(pi * (i + 0.75L) / (n + 0.5L));
    long double dp = 0;
    for (int it = 0; it < 100; ++it) {
      long double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const long double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const long double dx = p1 / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-21L) break;
    }
    (*nodes)[i] = 0.5L * (1 - x);
    (*weights)[i] = 1 / ((1 - x * x) * dp * dp);  // (2 / ((1-x^2) P'^2)) / 2
  }
}

namespace {
const std::pair<std::vector<long double>, std::vector<long double>>& cached_rule(int n) {
  static std::mutex mu;
  static std::map<int, std::pair<std::vector<long double>, std::vector<long double>>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(n);
  if (it == cache.end()) {
    std::pair<std::vector<long double>, std::vector<long double>> r;
    gauss_legendre_unit(n, &r.first, &r.second);
    it = cache.emplace(n, std::move(r)).first;
  }
  return it->second;
}
}  // namespace

long double objective_F(const ErrorKernel& ek, double d, int panels, int nodes) {
  const auto& rule = cached_rule(nodes);
  const long double h = static_cast<long double>(d) / panels;
  long double sum = 0;
  for (int p = 0; p < panels; ++p)
    for (int i = 0; i < nodes; ++i) sum += rule.second[i] * ek.E_over_w2(h * (p + rule.first[i]));
  return sum * h;
}

QuadratureBasis make_quadrature_basis(int degree, int support, double d, int panels, int nodes) {
  const long double pi = 3.141592653589793238462643383279502884L;
  QuadratureBasis b;
  b.degree = degree;
  b.support = support;
  b.d = d;
  const auto& rule = cached_rule(nodes);
  const auto& fine = cached_rule(40);
  const long double h = static_cast<long double>(d) / panels;
  for (int p = 0; p < panels; ++p)
    for (int i = 0; i < nodes; ++i) {
      const long double w = h * (p + rule.first[i]);
      b.nodes.push_back(w);
      b.weights.push_back(h * rule.second[i]);
      const long double th = 2 * pi * w;
      for (int j = 0; j < support; ++j)
        for (int l = 0; l <= degree; ++l) {
          long double re = 0;  // Re integral_0^1 u^l exp(-i th (u + x_j)) du; phi is even, so the real part is phi^
          for (size_t q = 0; q < fine.first.size(); ++q) {
            const long double u = fine.first[q];
            re += fine.second[q] * std::pow(u, l) * std::cos(th * (u + j - 0.5L * support));
          }
          b.phi_basis.push_back(re);
        }
      for (int k = 1; k <= ErrorKernel::kMaxCos; ++k) b.cos_k.push_back(std::cos(th * k));
    }
  return b;
}

long double objective_F(const ErrorKernel& ek, const QuadratureBasis& b) {
  const auto& p = ek.pieces();
  const size_t nc = p.size();
  long double sum = 0;
  for (size_t i = 0; i < b.nodes.size(); ++i) {
    long double ph = 0;
    const long double* row = &b.phi_basis[i * nc];
    for (size_t c = 0; c < nc; ++c) ph += row[c] * p[c];
    sum += b.weights[i] * ek.E_over_w2_given(b.nodes[i], ph, &b.cos_k[i * ErrorKernel::kMaxCos]);
  }
  return sum;
}

double objective_F(const QuasiInterpolator& k, double d) {
  return static_cast<double>(objective_F(ErrorKernel(k), d));
}

}  // namespace qi_design
