#include "qi_design/shift_response.h"

#include <cmath>
#include <complex>
#include <limits>

#include "symmetric_filter.h"

namespace qi_design {

namespace {
using filter::cosine_sum;
const auto half_taps = filter::half_taps<double>;
// sum_{k >= 1} 2 (2 pi k)^n |c_k|: a bound of the n-th derivative of c_0 + 2 sum c_k cos(2 pi k w).
double derivative_bound(const std::vector<double>& c, int n = 1) {
  double s = 0;
  for (std::size_t k = 1; k < c.size(); ++k) s += 2 * std::pow(2 * M_PI * static_cast<double>(k), n) * std::fabs(c[k]);
  return s;
}
// The first derivative of c_0 + 2 sum c_k cos(2 pi k w).
double cosine_sum_derivative(const std::vector<double>& c, double w) {
  double v = 0;
  for (std::size_t k = 1; k < c.size(); ++k) {
    const double a = 2 * M_PI * static_cast<double>(k);
    v -= 2 * c[k] * a * std::sin(a * w);
  }
  return v;
}
}  // namespace

ShiftResponse::ShiftResponse(const QuasiInterpolator& k)
    : N_(k.degree), W_(k.support), pieces_(k.pieces.data(), k.pieces.data() + k.pieces.size()),
      e_(half_taps(k.ifir)), d_(half_taps(k.fir)) {
  const double centre = 0.5 * (W_ - 1);
  for (int j = 0; j < W_; ++j) {
    double a = 0, da = 0;
    for (int i = 0; i <= N_; ++i) {
      const double c = std::fabs(pieces_[static_cast<std::size_t>(j * (N_ + 1) + i)]);
      a += c;
      da += i * c;
    }
    double dda = 0;
    for (int i = 2; i <= N_; ++i) dda += i * (i - 1) * std::fabs(pieces_[static_cast<std::size_t>(j * (N_ + 1) + i)]);
    p_sum_ += a;
    dp_sum_ += da;
    jp_sum_ += std::fabs(j - centre) * a;
    ddp_sum_ += dda;
    jdp_sum_ += std::fabs(j - centre) * da;
    jjp_sum_ += (j - centre) * (j - centre) * a;
  }
  e_abs1_ = derivative_bound(e_);
  d_abs1_ = derivative_bound(d_);
  e_abs2_ = derivative_bound(e_, 2);
  d_abs2_ = derivative_bound(d_, 2);
  d_abs0_ = std::fabs(d_[0]);
  for (std::size_t i = 1; i < d_.size(); ++i) d_abs0_ += 2 * std::fabs(d_[i]);
}

double ShiftResponse::q_abs(double w) const { return std::fabs(cosine_sum(d_, w) / cosine_sum(e_, w)); }

void ShiftResponse::piece_values(double u, double* out) const {
  for (int j = 0; j < W_; ++j) {
    double v = 0;
    for (int i = N_; i >= 0; --i) v = v * u + pieces_[static_cast<std::size_t>(j * (N_ + 1) + i)];
    out[j] = v;
  }
}

double ShiftResponse::p_abs(double u, double w) const {
  double v[16];
  piece_values(u, v);
  std::complex<double> s = 0;
  const std::complex<double> z = std::polar(1.0, 2 * M_PI * w);
  std::complex<double> zj = 1;
  for (int j = 0; j < W_; ++j, zj *= z) s += v[j] * zj;
  return std::abs(s);
}

double ShiftResponse::operator()(double u, double w) const { return q_abs(w) * p_abs(u, w); }

double ShiftResponse::tau_of(double u) const {
  const double t = u - 0.5 * W_;
  return t - std::floor(t);
}

void ShiftResponse::q_bounds(double w, double r, double* q_max, double* dq_max) const {
  // e^ >= e^(w) - r max|e^'| on the band (mean value theorem); likewise for d^.
  const double e_lo = cosine_sum(e_, w) - r * e_abs1_;
  if (!(e_lo > 0)) {
    *q_max = *dq_max = std::numeric_limits<double>::infinity();
    return;
  }
  const double d_hi = std::min(d_abs0_, std::fabs(cosine_sum(d_, w)) + r * d_abs1_);
  *q_max = d_hi / e_lo;
  // q' = d'/e - d e'/e^2.
  *dq_max = d_abs1_ / e_lo + d_hi * e_abs1_ / (e_lo * e_lo);
}

void ShiftResponse::centred_with_gradient(double u, double w, std::complex<double>* h, std::complex<double>* h_u,
                                          std::complex<double>* h_w) const {
  const double centre = 0.5 * (W_ - 1);
  std::complex<double> p = 0, pu = 0, pw = 0;
  for (int j = 0; j < W_; ++j) {
    double v = 0, dv = 0;
    for (int i = N_; i >= 0; --i) {
      dv = dv * u + v;
      v = v * u + pieces_[static_cast<std::size_t>(j * (N_ + 1) + i)];
    }
    const double a = 2 * M_PI * (j - centre);
    const std::complex<double> z = std::polar(1.0, a * w);
    p += v * z;
    pu += dv * z;
    pw += std::complex<double>(0, a) * v * z;
  }
  const double e = cosine_sum(e_, w), d = cosine_sum(d_, w);
  const double q = d / e, dq = (cosine_sum_derivative(d_, w) * e - d * cosine_sum_derivative(e_, w)) / (e * e);
  *h = q * p;
  *h_u = q * pu;
  *h_w = dq * p + q * pw;
}

void ShiftResponse::second_derivative_bounds(double w, double r, double* m_uu, double* m_uw, double* m_ww) const {
  double q, dq;
  q_bounds(w, r, &q, &dq);
  if (!std::isfinite(q)) {
    *m_uu = *m_uw = *m_ww = std::numeric_limits<double>::infinity();
    return;
  }
  const double e_lo = cosine_sum(e_, w) - r * e_abs1_;
  const double d_hi = std::min(d_abs0_, std::fabs(cosine_sum(d_, w)) + r * d_abs1_);
  // q'' = d''/e - (2 d' e' + d e'')/e^2 + 2 d e'^2/e^3.
  const double ddq = d_abs2_ / e_lo + (2 * d_abs1_ * e_abs1_ + d_hi * e_abs2_) / (e_lo * e_lo) +
                     2 * d_hi * e_abs1_ * e_abs1_ / (e_lo * e_lo * e_lo);
  const double tp = 2 * M_PI;
  *m_uu = q * ddp_sum_;
  *m_uw = dq * dp_sum_ + q * tp * jdp_sum_;
  *m_ww = ddq * p_sum_ + 2 * dq * tp * jp_sum_ + q * tp * tp * jjp_sum_;
}

ShiftGridMax shift_response_grid_max(const ShiftResponse& r, int nu, int nw) {
  const int W = r.support();
  std::vector<double> values(static_cast<std::size_t>((nu + 1) * W));
  for (int i = 0; i <= nu; ++i) r.piece_values(static_cast<double>(i) / nu, &values[static_cast<std::size_t>(i * W)]);
  std::vector<double> re(static_cast<std::size_t>(W)), im(static_cast<std::size_t>(W));
  ShiftGridMax best;
  best.gain = -1;
  for (int j = 0; j <= nw; ++j) {
    const double w = 0.5 * j / nw;
    const double q = r.q_abs(w);
    for (int t = 0; t < W; ++t) re[t] = std::cos(2 * M_PI * w * t), im[t] = std::sin(2 * M_PI * w * t);
    for (int i = 0; i <= nu; ++i) {
      const double* v = &values[static_cast<std::size_t>(i * W)];
      double a = 0, b = 0;
      for (int t = 0; t < W; ++t) a += v[t] * re[t], b += v[t] * im[t];
      const double g = q * std::sqrt(a * a + b * b);
      if (g > best.gain) best = {g, static_cast<double>(i) / nu, w};
    }
  }
  return best;
}

}  // namespace qi_design
