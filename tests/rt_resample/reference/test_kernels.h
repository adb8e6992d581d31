// Kernels built inside the tests from their textbook definitions (independent of qi-design's
// generated header): B-splines of any degree (cardinal with their IFIR [beta^n(k)], or plain),
// Keys' cubic, and quasi-interpolating FIR variants. Pieces are obtained by interpolating the
// closed form on each unit piece, so no transcription of coefficients is involved.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rt_resample/kernel_def.h"

namespace testk {

struct OwnedKernel {
  std::string name;
  std::vector<double> pieces, ifir, fir, causal;
  rt_resample::KernelDef def{};
};

// Solves the small dense system a x = b (Gaussian elimination with partial pivoting).
inline std::vector<double> solve_dense(std::vector<std::vector<double>> a, std::vector<double> b) {
  const int n = static_cast<int>(b.size());
  for (int c = 0; c < n; ++c) {
    int p = c;
    for (int r = c + 1; r < n; ++r) if (std::fabs(a[r][c]) > std::fabs(a[p][c])) p = r;
    std::swap(a[c], a[p]);
    std::swap(b[c], b[p]);
    for (int r = c + 1; r < n; ++r) {
      const double f = a[r][c] / a[c][c];
      for (int k = c; k < n; ++k) a[r][k] -= f * a[c][k];
      b[r] -= f * b[c];
    }
  }
  std::vector<double> x(n);
  for (int r = n - 1; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < n; ++k) s -= a[r][k] * x[k];
    x[r] = s / a[r][r];
  }
  return x;
}

inline double bspline(int n, double x) {
  double s = 0, binom = 1, fact = 1;
  for (int k = 1; k <= n; ++k) fact *= k;
  for (int k = 0; k <= n + 1; ++k) {
    const double t = x + 0.5 * (n + 1) - k;
    if (t > 0) s += (k % 2 ? -1 : 1) * binom * std::pow(t, n);
    binom = binom * (n + 1 - k) / (k + 1);
  }
  return s / fact;
}

inline double keys(double x) {
  const double a = std::fabs(x);
  if (a < 1) return 1.5 * a * a * a - 2.5 * a * a + 1;
  if (a < 2) return -0.5 * a * a * a + 2.5 * a * a - 4 * a + 2;
  return 0;
}

inline std::unique_ptr<OwnedKernel> make_kernel(const std::string& name, int degree, int support,
                                                const std::function<double(double)>& phi,
                                                std::vector<double> ifir, std::vector<double> fir,
                                                int order, bool with_causal = false) {
  auto k = std::make_unique<OwnedKernel>();
  k->name = name;
  for (int j = 0; j < support; ++j) {
    std::vector<std::vector<double>> a(degree + 1, std::vector<double>(degree + 1));
    std::vector<double> b(degree + 1);
    for (int i = 0; i <= degree; ++i) {
      const double u = (i + 0.5) / (degree + 1);
      for (int p = 0; p <= degree; ++p) a[i][p] = std::pow(u, p);
      b[i] = phi(j + u - 0.5 * support);
    }
    const auto c = solve_dense(a, b);
    k->pieces.insert(k->pieces.end(), c.begin(), c.end());
  }
  k->ifir = std::move(ifir);
  k->fir = fir.empty() ? std::vector<double>{1.0} : std::move(fir);
  auto& d = k->def;
  d.name = k->name.c_str();
  d.degree = degree;
  d.support = support;
  d.pieces = k->pieces.data();
  d.ifir_taps = static_cast<int>(k->ifir.size());
  d.ifir = k->ifir.empty() ? nullptr : k->ifir.data();
  d.fir_taps = static_cast<int>(k->fir.size());
  d.fir = k->fir.data();
  d.order = order;
  d.ifir_gain = 1.0;
  if (with_causal && k->ifir.size() == 3) {
    // e(z) = g (1 + a/z)(1 + a z): g (1 + a^2) = e0, g a = e1, |a| < 1.
    const double e0 = k->ifir[1], e1 = k->ifir[2];
    const double r = e0 / e1;  // a + 1/a = r
    const double a = (r > 0 ? 1 : -1) * (std::fabs(r) - std::sqrt(r * r - 4)) / 2;
    k->causal = {a};
    d.ifir_gain = e1 / a;
    d.ifir_causal = k->causal.data();
  }
  return k;
}

// Cardinal B-spline of degree n: phi = beta^n, ifir = [beta^n(k)] (interpolating, order n + 1).
inline std::unique_ptr<OwnedKernel> cardinal_bspline(int n, bool with_causal = false) {
  std::vector<double> e;
  const int m = (n + 1) / 2 - (n % 2 == 0 ? 0 : 0);
  for (int k = -m; k <= m; ++k) e.push_back(bspline(n, k));
  // Drop zero end taps (degree 1: [0, 1, 0]).
  while (e.size() > 1 && std::fabs(e.front()) < 1e-15) {
    e.erase(e.begin());
    e.pop_back();
  }
  if (e.size() == 1) e.clear();
  return make_kernel("cardinal-bspline" + std::to_string(n), n, n + 1,
                     [n](double x) { return bspline(n, x); }, e, {}, n + 1, with_causal);
}

}  // namespace testk
