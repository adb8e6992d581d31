#include "rt_resample/engine/pixel_format.h"

#include <cctype>
#include <string>

namespace rt_resample {
namespace engine {

namespace {
struct NamedFormat {
  const char* name;
  PixelFormat format;
};
constexpr NamedFormat kNames[] = {
    {"gray8", PixelFormat::kGray8},   {"rgb24", PixelFormat::kRgb24}, {"bgr24", PixelFormat::kBgr24},
    {"rgba32", PixelFormat::kRgba32}, {"yuyv", PixelFormat::kYuyv},   {"nv12", PixelFormat::kNv12},
    {"gray16", PixelFormat::kGray16}, {"grey", PixelFormat::kGray8},  {"gray", PixelFormat::kGray8},
    {"grey16", PixelFormat::kGray16}, {"grayf32", PixelFormat::kGrayF32}, {"greyf32", PixelFormat::kGrayF32},
    {"i420", PixelFormat::kI420},     {"yu12", PixelFormat::kI420},   {"grey8", PixelFormat::kGray8},
};
}  // namespace

const char* pixel_format_name(PixelFormat format) {
  for (const NamedFormat& n : kNames) {
    if (n.format == format) return n.name;
  }
  return "?";
}

bool parse_pixel_format(std::string_view name, PixelFormat* format) {
  std::string lower(name);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const NamedFormat& n : kNames) {
    if (lower == n.name) {
      *format = n.format;
      return true;
    }
  }
  return false;
}

int sample_bytes(PixelFormat format) {
  return format == PixelFormat::kGray16 ? 2 : format == PixelFormat::kGrayF32 ? 4 : 1;
}

const char* frame_size_problem(PixelFormat format, int width, int height) {
  if (width <= 0 || height <= 0) return "frame width and height must be positive";
  if (width > 32767 || height > 32767) return "frame width and height must be at most 32767";
  if (format == PixelFormat::kYuyv && width % 2) return "YUYV needs an even width";
  if (format == PixelFormat::kNv12 && (width % 2 || height % 2))
    return "NV12 needs an even width and height";
  if (format == PixelFormat::kI420 && (width % 2 || height % 2))
    return "I420 needs an even width and height";
  return "";
}

namespace {
std::size_t bytes_per_pixel_plane0(PixelFormat f) {
  switch (f) {
    case PixelFormat::kGray8: return 1;
    case PixelFormat::kRgb24:
    case PixelFormat::kBgr24: return 3;
    case PixelFormat::kRgba32: return 4;
    case PixelFormat::kYuyv: return 2;
    case PixelFormat::kNv12: return 1;
    case PixelFormat::kGray16: return 2;
    case PixelFormat::kGrayF32: return 4;
    case PixelFormat::kI420: return 1;
  }
  return 1;
}

template <typename Byte>
BasicFrameView<Byte> packed(PixelFormat format, int width, int height, Byte* data) {
  BasicFrameView<Byte> f;
  f.format = format;
  f.width = width;
  f.height = height;
  f.plane[0] = data;
  f.stride[0] = std::ptrdiff_t(bytes_per_pixel_plane0(format)) * width;
  if (format == PixelFormat::kNv12) {
    f.plane[1] = data + f.stride[0] * height;
    f.stride[1] = width;  // width / 2 pairs of U,V bytes
  } else if (format == PixelFormat::kI420) {
    f.plane[1] = data + f.stride[0] * height;
    f.stride[1] = f.stride[2] = width / 2;
    f.plane[2] = f.plane[1] + f.stride[1] * (height / 2);
  }
  return f;
}
}  // namespace

std::size_t packed_frame_bytes(PixelFormat format, int width, int height) {
  const std::size_t luma = bytes_per_pixel_plane0(format) * std::size_t(width) * height;
  return format == PixelFormat::kNv12 || format == PixelFormat::kI420 ? luma + luma / 2 : luma;
}

int plane_count(PixelFormat format) {
  return format == PixelFormat::kNv12 ? 2 : format == PixelFormat::kI420 ? 3 : 1;
}

FrameView packed_frame(PixelFormat format, int width, int height, uint8_t* data) {
  return packed(format, width, height, data);
}
ConstFrameView packed_frame(PixelFormat format, int width, int height, const uint8_t* data) {
  return packed(format, width, height, data);
}

}  // namespace engine
}  // namespace rt_resample
