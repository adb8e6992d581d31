// Tensor-product reconstruction f~(x, y) = sum_k,l c_kl phi(x - k) phi(y - l) at map positions,
// optionally averaged over a box (antialiased downscaling), in double.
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

void check_shapes(ImageView<const double> coeffs, const CoordMap& map, const KernelDef& kernel,
                  ImageView<double> out) {
  const std::string why = validate_kernel(kernel);
  if (!why.empty()) throw std::invalid_argument(why);
  if (coeffs.empty()) throw std::invalid_argument("resample: empty input image");
  const std::size_t n = std::size_t(map.width) * std::size_t(map.height);
  if (map.width < 0 || map.height < 0 || map.x.size() != n || map.y.size() != n)
    throw std::invalid_argument("resample: map size does not match its width x height");
  if (out.width != map.width || out.height != map.height || out.channels != coeffs.channels)
    throw std::invalid_argument("resample: output must be map.width x map.height with the input's channels");
}

bool outside(double x, double y, const ImageView<const double>& img) {
  return !(x >= -0.5 && x <= img.width - 0.5 && y >= -0.5 && y <= img.height - 0.5);
}

// Weights of one axis: point taps (box <= 0) or box-averaged taps.
long axis_weights(const KernelDef& kernel, double p, double box, std::vector<double>& w) {
  if (box > 0) {
    w.resize(box_tap_count(kernel, box));
    return kernel_box_weights(kernel, p, box, w.data());
  }
  w.resize(kernel.support);
  return kernel_weights(kernel, p, w.data());
}

void reconstruct(ImageView<const double> coeffs, const CoordMap& map, double box_x, double box_y,
                 const KernelDef& kernel, BorderSpec border, ImageView<double> out) {
  check_shapes(coeffs, map, kernel, out);
  std::vector<double> wx, wy, acc(coeffs.channels);
  std::vector<long> ix, iy;
  for (int j = 0; j < map.height; ++j) {
    for (int i = 0; i < map.width; ++i) {
      const std::size_t p = std::size_t(j) * map.width + i;
      const double x = map.x[p], y = map.y[p];
      if (!std::isfinite(x) || !std::isfinite(y))
        throw std::invalid_argument("resample: non-finite map coordinate at output pixel (" +
                                    std::to_string(i) + ", " + std::to_string(j) + ")");
      if (border.mode == Border::kConstant && outside(x, y, coeffs)) {
        for (int c = 0; c < out.channels; ++c) out.at(i, j, c) = border.fill;
        continue;
      }
      const long kx = axis_weights(kernel, x, box_x, wx);
      const long ky = axis_weights(kernel, y, box_y, wy);
      ix.resize(wx.size());
      iy.resize(wy.size());
      for (std::size_t t = 0; t < wx.size(); ++t) ix[t] = extend_index(kx + long(t), coeffs.width, border.mode);
      for (std::size_t t = 0; t < wy.size(); ++t) iy[t] = extend_index(ky + long(t), coeffs.height, border.mode);
      std::fill(acc.begin(), acc.end(), 0.0);
      for (std::size_t ty = 0; ty < wy.size(); ++ty) {
        if (wy[ty] == 0.0) continue;
        for (std::size_t tx = 0; tx < wx.size(); ++tx) {
          const double w = wy[ty] * wx[tx];
          for (int c = 0; c < coeffs.channels; ++c) acc[c] += w * coeffs.at(int(ix[tx]), int(iy[ty]), c);
        }
      }
      for (int c = 0; c < out.channels; ++c) out.at(i, j, c) = acc[c];
    }
  }
}

}  // namespace

void resample(ImageView<const double> coeffs, const CoordMap& map, const KernelDef& kernel,
              BorderSpec border, ImageView<double> out) {
  reconstruct(coeffs, map, 0.0, 0.0, kernel, border, out);
}

void resample_box(ImageView<const double> coeffs, const CoordMap& map, double box_x, double box_y,
                  const KernelDef& kernel, BorderSpec border, ImageView<double> out) {
  if (!std::isfinite(box_x) || !std::isfinite(box_y) || box_x > 1e6 || box_y > 1e6)
    throw std::invalid_argument("resample_box: box size must be finite and reasonable");
  reconstruct(coeffs, map, box_x, box_y, kernel, border, out);
}

Image<double> warp(ImageView<const double> image, const CoordMap& map, const KernelDef& kernel,
                   BorderSpec border, double box_x, double box_y) {
  if (image.empty()) throw std::invalid_argument("warp: empty input image");
  Image<double> coeffs(image.width, image.height, image.channels);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < image.channels; ++c) coeffs.view().at(x, y, c) = image.at(x, y, c);
  prefilter(coeffs.view(), kernel, border);
  Image<double> out(map.width, map.height, image.channels);
  if (box_x > 0 || box_y > 0) {
    resample_box(coeffs.view(), map, box_x, box_y, kernel, border, out.view());
  } else {
    resample(coeffs.view(), map, kernel, border, out.view());
  }
  return out;
}

}  // namespace reference
}  // namespace rt_resample
