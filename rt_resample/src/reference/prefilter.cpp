// The prefilter c = q * f, q = FIR * IFIR^-1, separable, in double.
//
// The IFIR part is a banded linear system per line (thesis §3.6, matrix (3.29) for the
// half-sample symmetric extension): row i of A holds e_j at column extend(i + j), so the mirrored
// (or clamped) extension of c is folded into the first and last m rows. A is factored A = L U
// without pivoting (e(omega) > 0 makes it diagonally dominant in practice); the rows of L and U
// converge to the minimum-phase factor of e(z) = gain A(z) A(1/z), so only the first rows are
// computed until they reach that steady state, the middle rows are the steady state, and the last m
// rows (where the extension folds again) are computed exactly.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "rt_resample/kernels.h"
#include "rt_resample/reference.h"

namespace rt_resample {
namespace reference {

namespace {

void require_valid(const KernelDef& kernel) {
  const std::string why = validate_kernel(kernel);
  if (!why.empty()) throw std::invalid_argument(why);
}

// out[i] = sum_j taps[r + j] * in[extend(i + j)], in and out distinct, n samples each.
void filter_line(const double* taps, int n_taps, Border mode, const double* in, double* out,
                 int n) {
  const int r = n_taps / 2;
  for (int i = 0; i < n; ++i) {
    double s = 0;
    for (int j = -r; j <= r; ++j) s += taps[r + j] * in[extend_index(i + j, n, mode)];
    out[i] = s;
  }
}

// The rows of every channel: fn(first sample, sample stride, length).
template <typename Fn>
void for_each_row(ImageView<double> image, Fn&& fn) {
  for (int c = 0; c < image.channels; ++c)
    for (int y = 0; y < image.height; ++y) fn(&image.at(0, y, c), image.pixel_stride, image.width);
}

// The columns of each channel as one batch (fn(first sample, sample stride, lane stride, lanes)),
// so the vertical pass walks memory row by row instead of column by column.
template <typename Fn>
void for_each_column_batch(ImageView<double> image, Fn&& fn) {
  for (int c = 0; c < image.channels; ++c) fn(&image.at(0, 0, c), image.row_stride, image.pixel_stride, image.width);
}

// out = taps * in along the sample axis for `lanes` lines at once.
void convolve_lines(double* g, std::ptrdiff_t stride, std::ptrdiff_t lane_stride, int lanes, int n,
                    const double* taps, int n_taps, Border mode, std::vector<double>& tmp) {
  tmp.resize(std::size_t(n) * lanes);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < lanes; ++k) tmp[std::size_t(i) * lanes + k] = g[i * stride + k * lane_stride];
  const int r = n_taps / 2;
  for (int i = 0; i < n; ++i) {
    double* out = g + i * stride;
    for (int k = 0; k < lanes; ++k) out[k * lane_stride] = 0;
    for (int j = -r; j <= r; ++j) {
      const double w = taps[r + j];
      const double* src = &tmp[std::size_t(extend_index(i + j, n, mode)) * lanes];
      for (int k = 0; k < lanes; ++k) out[k * lane_stride] += w * src[k];
    }
  }
}

void convolve_line(double* line, std::ptrdiff_t stride, int n, const double* taps, int n_taps,
                   Border mode, std::vector<double>& a, std::vector<double>& b) {
  a.resize(n);
  b.resize(n);
  for (int i = 0; i < n; ++i) a[i] = line[i * stride];
  filter_line(taps, n_taps, mode, a.data(), b.data(), n);
  for (int i = 0; i < n; ++i) line[i * stride] = b[i];
}

}  // namespace

IfirLineSolver::IfirLineSolver(const KernelDef& kernel, int n, Border mode) : n_(n) {
  if (n < 1) throw std::invalid_argument("IfirLineSolver: line length must be >= 1");
  if (mode == Border::kConstant) mode = Border::kHalfSymmetric;
  const int m = kernel.ifir_taps / 2;
  m_ = m;
  lower_.assign(std::size_t(n) * m, 0.0);
  upper_.assign(std::size_t(n) * (m + 1), 0.0);
  if (kernel.ifir_taps == 0) {
    for (int i = 0; i < n; ++i) upper_[i] = 1.0;
    head_ = 0;
    return;
  }
  const double* e = kernel.ifir;  // e[m + j] = e_j

  // Steady state from the kernel, when it carries one.
  std::vector<double> steady_l(m), steady_u(m + 1);
  if (kernel.ifir_causal) {
    steady_u[0] = kernel.ifir_gain;
    for (int l = 1; l <= m; ++l) {
      steady_l[l - 1] = kernel.ifir_causal[l - 1];
      steady_u[l] = kernel.ifir_gain * kernel.ifir_causal[l - 1];
    }
  }
  const bool kernel_steady = kernel.ifir_causal != nullptr;

  std::vector<double> band(2 * m + 1);  // A(i, i + d) at band[m + d]
  auto L = [&](int i, int j) -> double& { return lower_[std::size_t(i) * m + (i - j - 1)]; };
  auto U = [&](int i, int j) -> double& { return upper_[std::size_t(i) * (m + 1) + (j - i)]; };

  auto exact_row = [&](int i) {
    std::fill(band.begin(), band.end(), 0.0);
    for (int j = -m; j <= m; ++j) {
      const long col = extend_index(i + j, n, mode);
      const long d = col - i;
      if (d < -m || d > m) throw std::logic_error("IfirLineSolver: extension leaves the band");
      band[m + d] += e[m + j];
    }
    const int k_lo = std::max(0, i - m);
    for (int j = k_lo; j < i; ++j) {
      double s = band[m + (j - i)];
      for (int k = std::max(k_lo, j - m); k < j; ++k) s -= L(i, k) * U(k, j);
      const double piv = U(j, j);
      L(i, j) = s / piv;
    }
    for (int j = i; j <= std::min(n - 1, i + m); ++j) {
      double s = band[m + (j - i)];
      for (int k = std::max(k_lo, j - m); k < i; ++k) s -= L(i, k) * U(k, j);
      U(i, j) = s;
    }
    if (!(std::fabs(U(i, i)) > 1e-300) || !std::isfinite(U(i, i)))
      throw std::invalid_argument(std::string("kernel '") + kernel.name +
                                  "': IFIR system is singular for this line length");
  };

  // Distance of row i from the steady state (rows i >= m, i + m < n only).
  auto distance = [&](int i, const std::vector<double>& sl, const std::vector<double>& su) {
    double d = 0;
    for (int l = 1; l <= m; ++l) d = std::fmax(d, std::fabs(L(i, i - l) - sl[l - 1]));
    for (int l = 0; l <= m; ++l) d = std::fmax(d, std::fabs(U(i, i + l) - su[l]) / std::fabs(su[0]));
    return d;
  };

  head_ = n;
  bool steady = false;
  for (int i = 0; i < n; ++i) {
    const bool toeplitz_row = i >= m && i + m < n;
    if (steady && toeplitz_row) {
      for (int l = 1; l <= m; ++l) L(i, i - l) = steady_l[l - 1];
      for (int l = 0; l <= m; ++l) U(i, i + l) = steady_u[l];
      continue;
    }
    exact_row(i);
    if (steady || !toeplitz_row) continue;
    if (kernel_steady) {
      steady = distance(i, steady_l, steady_u) <= 2e-15;
    } else if (i >= m + 1 && i - 1 + m < n) {
      std::vector<double> pl(m), pu(m + 1);
      for (int l = 1; l <= m; ++l) pl[l - 1] = L(i - 1, i - 1 - l);
      for (int l = 0; l <= m; ++l) pu[l] = U(i - 1, i - 1 + l);
      if (distance(i, pl, pu) <= 2e-16) {
        steady = true;
        for (int l = 1; l <= m; ++l) steady_l[l - 1] = L(i, i - l);
        for (int l = 0; l <= m; ++l) steady_u[l] = U(i, i + l);
      }
    }
    if (steady) head_ = i + 1;
  }
}

void IfirLineSolver::solve_lines(double* g, std::ptrdiff_t stride, std::ptrdiff_t lane_stride,
                                 int lanes) const {
  const int n = n_, m = m_;
  for (int i = 1; i < n; ++i) {
    double* row = g + i * stride;
    for (int l = 1; l <= std::min(m, i); ++l) {
      const double a = lower_[std::size_t(i) * m + l - 1];
      const double* prev = g + (i - l) * stride;
      for (int k = 0; k < lanes; ++k) row[k * lane_stride] -= a * prev[k * lane_stride];
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    const double* u = &upper_[std::size_t(i) * (m + 1)];
    double* row = g + i * stride;
    for (int l = 1; l <= m && i + l < n; ++l) {
      const double* next = g + (i + l) * stride;
      for (int k = 0; k < lanes; ++k) row[k * lane_stride] -= u[l] * next[k * lane_stride];
    }
    const double inv = 1.0 / u[0];
    for (int k = 0; k < lanes; ++k) row[k * lane_stride] *= inv;
  }
}

void IfirLineSolver::solve(double* g, std::ptrdiff_t stride) const {
  const int n = n_, m = m_;
  for (int i = 1; i < n; ++i) {
    double s = g[i * stride];
    for (int l = 1; l <= std::min(m, i); ++l) s -= lower_[std::size_t(i) * m + l - 1] * g[(i - l) * stride];
    g[i * stride] = s;
  }
  for (int i = n - 1; i >= 0; --i) {
    const double* u = &upper_[std::size_t(i) * (m + 1)];
    double s = g[i * stride];
    for (int l = 1; l <= m && i + l < n; ++l) s -= u[l] * g[(i + l) * stride];
    g[i * stride] = s / u[0];
  }
}

void convolve_separable(ImageView<double> image, const double* taps, int n_taps,
                        BorderSpec border) {
  if (n_taps < 1 || n_taps % 2 == 0) throw std::invalid_argument("convolve_separable: odd tap count");
  if (image.empty()) return;
  std::vector<double> a, b;
  for_each_row(image, [&](double* line, std::ptrdiff_t stride, int n) {
    convolve_line(line, stride, n, taps, n_taps, border.mode, a, b);
  });
  for_each_column_batch(image, [&](double* g, std::ptrdiff_t stride, std::ptrdiff_t lane, int lanes) {
    convolve_lines(g, stride, lane, lanes, image.height, taps, n_taps, border.mode, a);
  });
}

void prefilter(ImageView<double> image, const KernelDef& kernel, BorderSpec border) {
  require_valid(kernel);
  if (image.empty()) return;
  const Border mode = border.mode == Border::kConstant ? Border::kHalfSymmetric : border.mode;
  const bool has_fir = !(kernel.fir_taps == 1 && kernel.fir[0] == 1.0);
  const bool has_ifir = kernel.ifir_taps > 0;
  if (!has_fir && !has_ifir) return;
  std::vector<double> a, b;
  if (has_ifir) {
    const IfirLineSolver rows(kernel, image.width, mode);
    for_each_row(image, [&](double* line, std::ptrdiff_t stride, int n) {
      if (has_fir) convolve_line(line, stride, n, kernel.fir, kernel.fir_taps, mode, a, b);
      rows.solve(line, stride);
    });
    const IfirLineSolver cols(kernel, image.height, mode);
    for_each_column_batch(image, [&](double* g, std::ptrdiff_t stride, std::ptrdiff_t lane, int lanes) {
      if (has_fir) convolve_lines(g, stride, lane, lanes, image.height, kernel.fir, kernel.fir_taps, mode, a);
      cols.solve_lines(g, stride, lane, lanes);
    });
  } else {
    convolve_separable(image, kernel.fir, kernel.fir_taps, {mode, 0});
  }
}

}  // namespace reference
}  // namespace rt_resample
