#include "quality_experiments.h"

#include <algorithm>
#include <random>
#include <stdexcept>

#include "platform/image_file.h"
#include "rt_resample/image_convert.h"
#include "rt_resample/quality.h"
#include "rt_resample/reference.h"
#include "rt_resample/warps.h"

namespace quality {

using namespace rt_resample;

namespace {

Image<double> warp_once(const Image<double>& in, const KernelDef& k, const CoordMap& map) {
  return reference::warp(in.view(), map, k, {});
}

CoordMap projective(const Image<double>& img, const Projective& t) {
  return sample_map(img.width(), img.height(), projective_map(t, img.width(), img.height()));
}

Score score(const Image<double>& a, const Image<double>& b) {
  return {psnr_disc(a.view(), b.view()), ssim_disc(a.view(), b.view())};
}

}  // namespace

Image<double> load_image(const std::string& path, int crop_w, int crop_h) {
  const platform::ImageFile f = platform::read_image(path);
  Image<double> img = f.format == platform::SampleFormat::kU8    ? convert_image<double>(f.u8.view())
                      : f.format == platform::SampleFormat::kU16 ? convert_image<double>(f.u16.view())
                                                                 : convert_image<double>(f.f32.view());
  const int w = crop_w > 0 ? std::min(crop_w, img.width()) : img.width();
  const int h = crop_h > 0 ? std::min(crop_h, img.height()) : img.height();
  if (w == img.width() && h == img.height()) return img;
  Image<double> c(w, h, img.channels());
  const int x0 = (img.width() - w) / 2, y0 = (img.height() - h) / 2;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int ch = 0; ch < img.channels(); ++ch) c.view().at(x, y, ch) = img.view().at(x0 + x, y0 + y, ch);
  return c;
}

Score compounded_rotations(const Image<double>& image, const KernelDef& k, int steps, double degrees) {
  const CoordMap map = projective(image, rotation(degrees, 0.5 * (image.width() - 1), 0.5 * (image.height() - 1)));
  Image<double> cur = image;
  for (int s = 0; s < steps; ++s) cur = warp_once(cur, k, map);
  return score(cur, image);
}

Score full_turn_rotations(const Image<double>& image, const KernelDef& k, int n) {
  if (n < 1) throw std::invalid_argument("full_turn_rotations: n must be >= 1");
  return compounded_rotations(image, k, n, 360.0 / n);
}

Score compounded_translations(const Image<double>& image, const KernelDef& k, int steps, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Image<double> cur = image;
  double sx = 0, sy = 0;
  for (int s = 0; s < steps; ++s) {
    double dx = u(rng), dy = u(rng);
    if (s == steps - 1) dx = -sx, dy = -sy;
    sx += dx;
    sy += dy;
    cur = warp_once(cur, k, projective(cur, translation(dx, dy)));
  }
  return score(cur, image);
}

std::vector<Score> roundtrip_translations(const Image<double>& image, const KernelDef& k, int groups,
                                          uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Image<double> cur = image;
  std::vector<Score> out;
  for (int g = 0; g < groups; ++g) {
    const double d1x = u(rng), d1y = u(rng), d2x = u(rng), d2y = u(rng);
    const double d[3][2] = {{d1x, d1y}, {d2x, d2y}, {-d1x - d2x, -d1y - d2y}};
    for (const auto& t : d) cur = warp_once(cur, k, projective(cur, translation(t[0], t[1])));
    out.push_back(score(cur, image));
  }
  return out;
}

Score half_pixel_translations(const Image<double>& image, const KernelDef& k, int steps) {
  if (steps % 2) throw std::invalid_argument("half_pixel_translations: steps must be even");
  const CoordMap map = projective(image, translation(0.5, 0.5));
  Image<double> cur = image;
  for (int s = 0; s < steps; ++s) cur = warp_once(cur, k, map);
  // The reference: the input moved by the integer steps/2 (exact, no resampling involved).
  const int n = steps / 2;
  Image<double> want(image.width(), image.height(), image.channels());
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      for (int c = 0; c < image.channels(); ++c)
        want.view().at(x, y, c) = image.view().at(int(extend_index(x - n, image.width(), Border::kHalfSymmetric)),
                                                  int(extend_index(y - n, image.height(), Border::kHalfSymmetric)), c);
  return score(cur, want);
}

}  // namespace quality
