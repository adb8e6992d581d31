#include "rt_resample/quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace rt_resample {

namespace {

void check_same(ImageView<const double> a, ImageView<const double> b) {
  if (a.empty() || a.width != b.width || a.height != b.height || a.channels != b.channels)
    throw std::invalid_argument("quality: images must be non-empty and of the same shape");
}

bool in_disc(int x, int y, int w, int h, DiscRegion r) {
  const double cx = 0.5 * (w - 1), cy = 0.5 * (h - 1), rad = r.radius_fraction * std::min(w, h);
  return (x - cx) * (x - cx) + (y - cy) * (y - cy) <= rad * rad;
}

}  // namespace

double mse_disc(ImageView<const double> a, ImageView<const double> b, DiscRegion region) {
  check_same(a, b);
  double sum = 0;
  long long n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (!in_disc(x, y, a.width, a.height, region)) continue;
      for (int c = 0; c < a.channels; ++c) {
        const double d = a.at(x, y, c) - b.at(x, y, c);
        sum += d * d;
        ++n;
      }
    }
  if (n == 0) throw std::invalid_argument("quality: the disc holds no pixel");
  return sum / double(n);
}

double psnr_disc(ImageView<const double> a, ImageView<const double> b, double peak, DiscRegion region) {
  const double mse = mse_disc(a, b, region);
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(peak * peak / mse);
}

double ssim_disc(ImageView<const double> a, ImageView<const double> b, double peak, DiscRegion region) {
  check_same(a, b);
  const int r = 5;
  double g[2 * r + 1], gs = 0;
  for (int i = -r; i <= r; ++i) gs += g[i + r] = std::exp(-i * i / (2 * 1.5 * 1.5));
  for (double& v : g) v /= gs;
  const double c1 = (0.01 * peak) * (0.01 * peak), c2 = (0.03 * peak) * (0.03 * peak);
  const int w = a.width, h = a.height;
  // Separable Gaussian moments; windows are clamped at the image edge (the disc keeps them inside
  // for the usual radius).
  auto blur = [&](const std::vector<double>& in) {
    std::vector<double> tmp(in.size()), out(in.size());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double s = 0;
        for (int i = -r; i <= r; ++i) s += g[i + r] * in[std::size_t(y) * w + std::clamp(x + i, 0, w - 1)];
        tmp[std::size_t(y) * w + x] = s;
      }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double s = 0;
        for (int i = -r; i <= r; ++i) s += g[i + r] * tmp[std::size_t(std::clamp(y + i, 0, h - 1)) * w + x];
        out[std::size_t(y) * w + x] = s;
      }
    return out;
  };
  double total = 0;
  for (int c = 0; c < a.channels; ++c) {
    std::vector<double> pa(std::size_t(w) * h), pb(pa.size()), aa(pa.size()), bb(pa.size()), ab(pa.size());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = std::size_t(y) * w + x;
        pa[i] = a.at(x, y, c);
        pb[i] = b.at(x, y, c);
        aa[i] = pa[i] * pa[i];
        bb[i] = pb[i] * pb[i];
        ab[i] = pa[i] * pb[i];
      }
    const auto ma = blur(pa), mb = blur(pb), saa = blur(aa), sbb = blur(bb), sab = blur(ab);
    double sum = 0;
    long long n = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!in_disc(x, y, w, h, region)) continue;
        const std::size_t i = std::size_t(y) * w + x;
        const double va = saa[i] - ma[i] * ma[i], vb = sbb[i] - mb[i] * mb[i], cov = sab[i] - ma[i] * mb[i];
        sum += ((2 * ma[i] * mb[i] + c1) * (2 * cov + c2)) /
               ((ma[i] * ma[i] + mb[i] * mb[i] + c1) * (va + vb + c2));
        ++n;
      }
    if (n == 0) throw std::invalid_argument("quality: the disc holds no pixel");
    total += sum / double(n);
  }
  return total / a.channels;
}

}  // namespace rt_resample
