// Image views and owned images: width, height, channels and element strides, for u8, u16, f32 and
// f64 samples, interleaved or planar.
//
// Sample (x, y, c) lives at data[y * row_stride + x * pixel_stride + c * channel_stride] (strides in
// elements, not bytes). Interleaved: pixel_stride = channels, channel_stride = 1. Planar:
// pixel_stride = 1, channel_stride = rows * row_stride.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rt_resample {

template <typename T>
struct ImageView {
  T* data = nullptr;
  int width = 0;
  int height = 0;
  int channels = 1;
  std::ptrdiff_t row_stride = 0;
  std::ptrdiff_t pixel_stride = 1;
  std::ptrdiff_t channel_stride = 1;

  T& at(int x, int y, int c = 0) const {
    return data[y * row_stride + x * pixel_stride + c * channel_stride];
  }
  bool empty() const { return width <= 0 || height <= 0 || channels <= 0; }
  // A read-only view of the same samples.
  operator ImageView<const T>() const {
    return {data, width, height, channels, row_stride, pixel_stride, channel_stride};
  }
};

template <typename T>
ImageView<T> interleaved_view(T* data, int width, int height, int channels) {
  return {data, width, height, channels, std::ptrdiff_t(width) * channels, channels, 1};
}

template <typename T>
ImageView<T> planar_view(T* data, int width, int height, int channels) {
  return {data, width, height, channels, width, 1, std::ptrdiff_t(width) * height};
}

// An owned, interleaved image.
template <typename T>
class Image {
 public:
  Image() = default;
  Image(int width, int height, int channels)
      : width_(width), height_(height), channels_(channels),
        samples_(std::size_t(width) * height * channels) {}
  ImageView<T> view() { return interleaved_view(samples_.data(), width_, height_, channels_); }
  ImageView<const T> view() const {
    return interleaved_view(samples_.data(), width_, height_, channels_);
  }
  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  std::vector<T>& samples() { return samples_; }
  const std::vector<T>& samples() const { return samples_; }

 private:
  int width_ = 0, height_ = 0, channels_ = 0;
  std::vector<T> samples_;
};

}  // namespace rt_resample
