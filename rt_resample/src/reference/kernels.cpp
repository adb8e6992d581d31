#include "rt_resample/kernels.h"

#include <cmath>
#include <cstring>
#include <initializer_list>

#if __has_include("generated/qi_kernels.h")
#include "generated/qi_kernels.h"
#define RT_RESAMPLE_HAVE_GENERATED 1
#endif

namespace rt_resample {

KernelList all_kernels() {
#ifdef RT_RESAMPLE_HAVE_GENERATED
  return {generated::kKernels, static_cast<int>(generated::kNumKernels)};
#else
  return {};
#endif
}

const KernelDef* find_kernel(std::string_view name) {
  for (const KernelDef& k : all_kernels()) {
    if (k.name && name == k.name) return &k;
  }
  return nullptr;
}

const KernelDef* default_kernel() {
  for (const char* preferred : {"sacht-quadratic", "sacht-published-quadratic"}) {
    if (const KernelDef* k = find_kernel(preferred)) return k;
  }
  const KernelList list = all_kernels();
  return list.count > 0 ? list.data : nullptr;
}

std::string kernel_names() {
  std::string names;
  for (const KernelDef& k : all_kernels()) {
    if (!names.empty()) names += ", ";
    names += k.name ? k.name : "?";
  }
  return names.empty() ? std::string("(none: rt_resample/generated/qi_kernels.h is missing)") : names;
}

namespace {

bool all_finite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

bool symmetric(const double* v, int n) {
  for (int i = 0; i < n / 2; ++i) {
    if (std::fabs(v[i] - v[n - 1 - i]) > 1e-12 * (1 + std::fabs(v[i]))) return false;
  }
  return true;
}

// Evaluates piece j of phi at local u, Horner.
double piece_value(const KernelDef& k, int j, double u) {
  const double* c = k.pieces + j * (k.degree + 1);
  double v = 0;
  for (int i = k.degree; i >= 0; --i) v = v * u + c[i];
  return v;
}

// Integral of piece j over [0, u].
double piece_integral(const KernelDef& k, int j, double u) {
  const double* c = k.pieces + j * (k.degree + 1);
  double v = 0;
  for (int i = k.degree; i >= 0; --i) v = v * u + c[i] / (i + 1);
  return v * u;
}

}  // namespace

std::string validate_kernel(const KernelDef& k) {
  const std::string who = std::string("kernel '") + (k.name ? k.name : "?") + "': ";
  if (k.degree < 0 || k.support < 1 || !k.pieces) return who + "needs degree >= 0, support >= 1, pieces";
  if (!all_finite(k.pieces, k.support * (k.degree + 1))) return who + "non-finite piece coefficient";
  if (k.ifir_taps != 0) {
    if (k.ifir_taps % 2 == 0 || !k.ifir) return who + "ifir must have an odd number of taps";
    if (!all_finite(k.ifir, k.ifir_taps) || !symmetric(k.ifir, k.ifir_taps))
      return who + "ifir must be finite and symmetric";
    // e(omega) = e0 + 2 sum e_j cos(2 pi j omega) must not vanish for the inverse to exist; the
    // minimum over a fine grid is a sufficient practical check.
    const int m = k.ifir_taps / 2;
    double lo = 1e300;
    for (int s = 0; s <= 512; ++s) {
      const double w = 0.5 * s / 512;
      double e = k.ifir[m];
      for (int j = 1; j <= m; ++j) e += 2 * k.ifir[m + j] * std::cos(2 * M_PI * j * w);
      lo = std::fmin(lo, e);
    }
    if (!(lo > 1e-9)) return who + "ifir frequency response is not positive (filter not invertible)";
    if (k.ifir_causal && !all_finite(k.ifir_causal, m)) return who + "non-finite ifir_causal";
    if (k.ifir_causal && !(k.ifir_gain > 0)) return who + "ifir_gain must be positive";
  }
  if (k.fir_taps < 1 || k.fir_taps % 2 == 0 || !k.fir) return who + "fir must have an odd number of taps";
  if (!all_finite(k.fir, k.fir_taps) || !symmetric(k.fir, k.fir_taps))
    return who + "fir must be finite and symmetric";
  return {};
}

double kernel_value(const KernelDef& k, double x) {
  const double z = x + 0.5 * k.support;
  const double j = std::floor(z);
  if (!(j >= 0 && j < k.support)) return 0.0;
  return piece_value(k, static_cast<int>(j), z - j);
}

long kernel_weights(const KernelDef& k, double x, double* w) {
  const double base = x - 0.5 * k.support;
  const double fl = std::floor(base);
  const double s = base - fl;
  for (int t = 0; t < k.support; ++t) w[t] = piece_value(k, k.support - 1 - t, s);
  return static_cast<long>(fl) + 1;
}

double kernel_integral(const KernelDef& k, double x) {
  const double z = x + 0.5 * k.support;
  if (!(z > 0)) return 0.0;
  const int full = z >= k.support ? k.support : static_cast<int>(std::floor(z));
  double v = 0;
  for (int j = 0; j < full; ++j) v += piece_integral(k, j, 1.0);
  if (full < k.support) v += piece_integral(k, full, z - full);
  return v;
}

int box_tap_count(const KernelDef& k, double width) {
  return static_cast<int>(std::ceil(width)) + k.support + 1;
}

long kernel_box_weights(const KernelDef& k, double x, double width, double* w) {
  const double lo = x - 0.5 * width, hi = x + 0.5 * width;
  // phi(t - k) is non-zero for t - k in [-W/2, W/2): k in (t - W/2, t + W/2]. Over t in [lo, hi]
  // the first k is floor(lo - W/2) + 1.
  const long k0 = static_cast<long>(std::floor(lo - 0.5 * k.support)) + 1;
  const int n = box_tap_count(k, width);
  for (int t = 0; t < n; ++t) {
    const double kk = static_cast<double>(k0 + t);
    w[t] = (kernel_integral(k, hi - kk) - kernel_integral(k, lo - kk)) / width;
  }
  return k0;
}

}  // namespace rt_resample
