#include "qi_design/error_kernel.h"

#include <cmath>
#include <complex>
#include <stdexcept>

#include <map>
#include <mutex>

#include "polynomial.h"
#include "symmetric_filter.h"
#include "qi_design/objective.h"

namespace qi_design {
namespace {

constexpr long double kPi = filter::kPi<long double>;
using filter::cosine_sum;
const auto half_taps = filter::half_taps<long double>;

using Series = std::vector<long double>;

Series mul(const Series& a, const Series& b) {
  Series r(a.size(), 0.0L);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; i + j < a.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

Series inverse(const Series& a) {
  Series r(a.size(), 0.0L);
  r[0] = 1 / a[0];
  for (size_t n = 1; n < a.size(); ++n) {
    long double s = 0;
    for (size_t k = 1; k <= n; ++k) s += a[k] * r[n - k];
    r[n] = -s / a[0];
  }
  return r;
}

// T[n][j * (N+1) + i] = integral_0^1 u^i (u + x_j)^n du, x_j = j - W/2, by a Gauss-Legendre rule
// that is exact for these polynomials (the binomial expansion would cancel badly for x_j < 0).
struct MomentTable {
  std::vector<long double> t;
};

const MomentTable& moment_table(int N, int W) {
  static std::mutex mu;
  static std::map<std::pair<int, int>, MomentTable> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find({N, W});
  if (it != cache.end()) return it->second;
  const int nmax = 2 * (ErrorKernel::kSeriesTerms + 1);
  std::vector<long double> x, w;
  gauss_legendre_unit((nmax + N) / 2 + 2, &x, &w);
  MomentTable m;
  m.t.assign((nmax + 1) * W * (N + 1), 0.0L);
  for (int j = 0; j < W; ++j)
    for (size_t q = 0; q < x.size(); ++q) {
      long double p = w[q];  // w (u + x_j)^n
      for (int n = 0; n <= nmax; ++n) {
        long double ui = 1;
        for (int i = 0; i <= N; ++i) {
          m.t[n * W * (N + 1) + j * (N + 1) + i] += p * ui;
          ui *= x[q];
        }
        p *= x[q] + j - 0.5L * W;
      }
    }
  return cache.emplace(std::make_pair(N, W), std::move(m)).first->second;
}

}  // namespace

std::vector<long double> cosine_sum_series(const std::vector<long double>& h, int terms) {
  Series r(terms, 0.0L);
  r[0] = h[0];
  for (size_t k = 1; k < h.size(); ++k) {
    long double t = 2 * h[k];  // (-1)^n (2 pi k)^(2n) / (2n)!
    const long double x2 = (2 * kPi * k) * (2 * kPi * k);
    for (int n = 0; n < terms; ++n) {
      r[n] += t;
      t *= -x2 / ((2 * n + 1) * (2 * n + 2));
    }
  }
  return r;
}

ErrorKernel::ErrorKernel(const QuasiInterpolator& k) : N_(k.degree), W_(k.support) {
  if (k.ifir.size() > 2 * kMaxCos + 1 || k.fir.size() > 2 * kMaxCos + 1 || W_ > kMaxCos + 1)
    throw std::invalid_argument(k.name + ": filters are limited to 17 taps and W to 9");
  pieces_.assign(k.pieces.data(), k.pieces.data() + k.pieces.size());
  std::vector<poly::Poly> p(W_);
  for (int j = 0; j < W_; ++j)
    for (int i = 0; i <= N_; ++i) p[j].push_back(k.pieces[j * (N_ + 1) + i]);

  // Jumps of the derivatives at the knots x_j = j - W/2 (right limit minus left limit).
  jumps_.assign((N_ + 1) * (W_ + 1), 0.0L);
  jump_norms_.assign(N_ + 1, 0.0L);
  std::vector<poly::Poly> der = p;
  for (int d = 0; d <= N_; ++d) {
    for (int j = 0; j <= W_; ++j) {
      const long double right = j < W_ ? poly::evaluate(der[j], 0) : 0;
      const long double left = j > 0 ? poly::evaluate(der[j - 1], 1) : 0;
      jumps_[d * (W_ + 1) + j] = right - left;
      jump_norms_[d] += std::fabs(right - left);
    }
    for (auto& q : der) q = poly::derivative(q);
  }

  autocorr_.assign(W_, 0.0L);
  for (int s = 0; s < W_; ++s)
    for (int j = s; j < W_; ++j) autocorr_[s] += poly::integrate_unit(poly::multiply(p[j], p[j - s]));

  const int terms = kSeriesTerms + 1;
  const MomentTable& mt = moment_table(N_, W_);
  moments_.assign(2 * terms + 1, 0.0L);
  for (int n = 0; n <= 2 * terms; ++n)
    for (int c = 0; c < W_ * (N_ + 1); ++c) moments_[n] += mt.t[n * W_ * (N_ + 1) + c] * k.pieces[c];

  e_half_ = half_taps(k.ifir);
  d_half_ = half_taps(k.fir);

  // Series in s = w^2 (index = power of s).
  Series phi(terms), a_half(autocorr_.begin(), autocorr_.end());
  long double c = 1;  // (-1)^n (2 pi)^(2n) / (2n)!
  for (int n = 0; n < terms; ++n) {
    phi[n] = c * moments_[2 * n];
    c *= -(2 * kPi) * (2 * kPi) / ((2 * n + 1) * (2 * n + 2));
  }
  const Series eh = cosine_sum_series(e_half_, terms);
  const Series dh = cosine_sum_series(d_half_, terms);
  const Series ah = cosine_sum_series(a_half, terms);
  Series b1 = eh, b2 = ah;
  const Series dphi = mul(dh, phi), phi2 = mul(phi, phi);
  for (int n = 0; n < terms; ++n) b1[n] -= dphi[n], b2[n] -= phi2[n];
  b1[0] = 0;  // structurally zero: sum e = sum d * integral phi = 1
  b2[0] = 0;  // structurally zero: partition of unity
  g1_series_.assign(b1.begin() + 1, b1.end());
  g2_series_.assign(b2.begin() + 1, b2.end());
  const Series inv_e2 = inverse(mul(eh, eh));
  Series num = mul(b1, b1);
  const Series t = mul(mul(dh, dh), b2);
  for (int n = 0; n < terms; ++n) num[n] += t[n];
  e_series_ = mul(num, inv_e2);
  e_series_[0] = 0;
}

long double ErrorKernel::phi_hat(long double w) const {
  if (std::fabs(w) < kSeriesLimit) {
    long double v = 0, s = 1;
    const long double x2 = (2 * kPi * w) * (2 * kPi * w);
    for (int n = 0; n <= kSeriesTerms; ++n) {
      v += s * moments_[2 * n];
      s *= -x2 / ((2 * n + 1) * (2 * n + 2));
    }
    return v;
  }
  const long double th = 2 * kPi * w;
  std::complex<long double> sum = 0;
  std::complex<long double> denom(0, th);  // (i th)^(d+1)
  for (int d = 0; d <= N_; ++d) {
    std::complex<long double> s = 0;
    for (int j = 0; j <= W_; ++j) {
      const long double jv = jumps_[d * (W_ + 1) + j];
      if (jv == 0) continue;
      const long double x = j - 0.5L * W_;
      s += jv * std::complex<long double>(std::cos(th * x), -std::sin(th * x));
    }
    sum += s / denom;
    denom *= std::complex<long double>(0, th);
  }
  return sum.real();
}

long double ErrorKernel::e_hat(long double w) const { return cosine_sum(e_half_, w); }
long double ErrorKernel::d_hat(long double w) const { return cosine_sum(d_half_, w); }

long double ErrorKernel::a_hat(long double w) const {
  std::vector<long double> h(autocorr_.begin(), autocorr_.end());
  return cosine_sum(h, w);
}

void ErrorKernel::brackets(long double w, long double* g1, long double* g2) const {
  if (std::fabs(w) < kSeriesLimit) {
    const long double s = w * w;
    long double v1 = 0, v2 = 0;
    for (int n = kSeriesTerms - 1; n >= 0; --n) v1 = v1 * s + g1_series_[n], v2 = v2 * s + g2_series_[n];
    *g1 = v1;
    *g2 = v2;
    return;
  }
  const long double ph = phi_hat(w);
  *g1 = (e_hat(w) - d_hat(w) * ph) / (w * w);
  *g2 = (a_hat(w) - ph * ph) / (w * w);
}

long double ErrorKernel::combine(long double w, long double g1, long double g2, long double e,
                                 long double d) const {
  return (w * w * g1 * g1 + d * d * g2) / (e * e);
}

long double ErrorKernel::E_over_w2(long double w) const {
  long double g1, g2;
  brackets(w, &g1, &g2);
  return combine(w, g1, g2, e_hat(w), d_hat(w));
}

long double ErrorKernel::E_over_w2_given(long double w, long double phi_hat_w, const long double* cos_k) const {
  auto sum = [&](const std::vector<long double>& h) {
    long double v = h[0];
    for (size_t k = 1; k < h.size(); ++k) v += 2 * h[k] * cos_k[k - 1];
    return v;
  };
  const long double e = sum(e_half_), d = sum(d_half_);
  long double g1, g2;
  if (std::fabs(w) < kSeriesLimit) {
    brackets(w, &g1, &g2);
  } else {
    g1 = (e - d * phi_hat_w) / (w * w);
    g2 = (sum(autocorr_) - phi_hat_w * phi_hat_w) / (w * w);
  }
  return combine(w, g1, g2, e, d);
}

long double ErrorKernel::E(long double w) const { return E_over_w2(w) * w * w; }

}  // namespace qi_design
