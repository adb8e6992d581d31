#include "platform/pixel_format.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "platform/frame.h"

namespace platform {

namespace {
std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}
}  // namespace

const char* pixel_format_name(PixelFormat format) {
  switch (format) {
    case PixelFormat::kRGB24: return "rgb24";
    case PixelFormat::kBGR24: return "bgr24";
    case PixelFormat::kYUYV: return "yuyv";
    case PixelFormat::kNV12: return "nv12";
    case PixelFormat::kI420: return "i420";
    case PixelFormat::kYUV444: return "yuv444";
    case PixelFormat::kGREY: return "grey";
    case PixelFormat::kMJPEG: return "mjpeg";
    case PixelFormat::kGREY16: return "grey16";
  }
  return "?";
}

std::optional<PixelFormat> parse_pixel_format(std::string_view name) {
  const std::string n = lower(name);
  if (n == "rgb24" || n == "rgb3" || n == "rgb") return PixelFormat::kRGB24;
  if (n == "bgr24" || n == "bgr3" || n == "bgr") return PixelFormat::kBGR24;
  if (n == "yuyv" || n == "yuy2") return PixelFormat::kYUYV;
  if (n == "nv12") return PixelFormat::kNV12;
  if (n == "i420" || n == "yu12" || n == "yuv420") return PixelFormat::kI420;
  if (n == "yuv444") return PixelFormat::kYUV444;
  if (n == "grey" || n == "gray" || n == "gray8" || n == "grey8" || n == "y8") return PixelFormat::kGREY;
  if (n == "mjpeg" || n == "mjpg" || n == "jpeg") return PixelFormat::kMJPEG;
  if (n == "grey16" || n == "gray16" || n == "y16") return PixelFormat::kGREY16;
  return std::nullopt;
}

std::string to_string(const FrameFormat& f) {
  return std::to_string(f.width) + "x" + std::to_string(f.height) + " " +
         rt_resample::engine::pixel_format_name(f.format);
}

std::optional<rt_resample::engine::PixelFormat> engine_format(PixelFormat format) {
  using E = rt_resample::engine::PixelFormat;
  switch (format) {
    case PixelFormat::kRGB24: return E::kRgb24;
    case PixelFormat::kBGR24: return E::kBgr24;
    case PixelFormat::kYUYV: return E::kYuyv;
    case PixelFormat::kNV12: return E::kNv12;
    case PixelFormat::kI420: return E::kI420;
    case PixelFormat::kGREY: return E::kGray8;
    case PixelFormat::kGREY16: return E::kGray16;
    case PixelFormat::kYUV444:
    case PixelFormat::kMJPEG: return std::nullopt;
  }
  return std::nullopt;
}

std::optional<PixelFormat> platform_format(rt_resample::engine::PixelFormat format) {
  using E = rt_resample::engine::PixelFormat;
  switch (format) {
    case E::kRgb24: return PixelFormat::kRGB24;
    case E::kBgr24: return PixelFormat::kBGR24;
    case E::kYuyv: return PixelFormat::kYUYV;
    case E::kNv12: return PixelFormat::kNV12;
    case E::kI420: return PixelFormat::kI420;
    case E::kGray8: return PixelFormat::kGREY;
    case E::kGray16: return PixelFormat::kGREY16;
    default: return std::nullopt;
  }
}

namespace {
int interleaved_channels(rt_resample::engine::PixelFormat f) {
  using E = rt_resample::engine::PixelFormat;
  return f == E::kGray8 ? 1 : f == E::kRgb24 || f == E::kBgr24 ? 3 : 0;
}
rt_resample::engine::PixelFormat format_for_channels(int channels) {
  if (channels != 1 && channels != 3)
    throw std::invalid_argument("8-bit images of 1 (grey) or 3 (RGB) channels only, not " + std::to_string(channels));
  return channels == 1 ? rt_resample::engine::PixelFormat::kGray8 : rt_resample::engine::PixelFormat::kRgb24;
}
template <typename Byte>
rt_resample::engine::BasicFrameView<Byte> frame_of_image(rt_resample::ImageView<Byte> v) {
  rt_resample::engine::BasicFrameView<Byte> f;
  f.format = format_for_channels(v.channels);
  if (v.pixel_stride != v.channels || v.channel_stride != 1)
    throw std::invalid_argument("the image must be interleaved (pixel stride = channels)");
  f.width = v.width;
  f.height = v.height;
  f.plane[0] = v.data;
  f.stride[0] = std::ptrdiff_t(v.row_stride);
  return f;
}
}  // namespace

FrameFormat frame_format_of(const ImageFormat& image) {
  return {format_for_channels(image.channels), image.width, image.height, YuvRange::kLimited};
}
rt_resample::engine::ConstFrameView frame_of(rt_resample::ImageView<const uint8_t> image) { return frame_of_image(image); }
rt_resample::engine::FrameView frame_of(rt_resample::ImageView<uint8_t> image) { return frame_of_image(image); }

ImageFormat image_format_of(const FrameFormat& frame) {
  const int c = interleaved_channels(frame.format);
  if (!c)
    throw std::invalid_argument(std::string(rt_resample::engine::pixel_format_name(frame.format)) +
                                " frames are not interleaved 8-bit images");
  return {frame.width, frame.height, c};
}

rt_resample::ImageView<const uint8_t> image_of(const rt_resample::engine::ConstFrameView& frame) {
  const int c = interleaved_channels(frame.format);
  if (!c)
    throw std::invalid_argument(std::string(rt_resample::engine::pixel_format_name(frame.format)) +
                                " frames are not interleaved 8-bit images");
  rt_resample::ImageView<const uint8_t> v = rt_resample::interleaved_view(frame.plane[0], frame.width, frame.height, c);
  v.row_stride = frame.stride[0];
  return v;
}

int working_channels(PixelFormat format) {
  return format == PixelFormat::kGREY || format == PixelFormat::kGREY16 ? 1 : 3;
}

size_t packed_frame_bytes(PixelFormat format, int width, int height) {
  const size_t n = size_t(width) * size_t(height);
  switch (format) {
    case PixelFormat::kRGB24:
    case PixelFormat::kBGR24:
    case PixelFormat::kYUV444: return 3 * n;
    case PixelFormat::kYUYV: return 2 * n;
    case PixelFormat::kNV12:
    case PixelFormat::kI420: return n + 2 * (size_t((width + 1) / 2) * size_t((height + 1) / 2));
    case PixelFormat::kGREY: return n;
    case PixelFormat::kGREY16: return 2 * n;
    case PixelFormat::kMJPEG: return 0;
  }
  return 0;
}

const char* chroma_siting_name(ChromaSiting siting) {
  switch (siting) {
    case ChromaSiting::kMpeg2: return "mpeg2";
    case ChromaSiting::kCenter: return "center";
    case ChromaSiting::kTopLeft: return "topleft";
  }
  return "?";
}

std::optional<ChromaSiting> parse_chroma_siting(std::string_view name) {
  const std::string n = lower(name);
  if (n == "mpeg2" || n == "left") return ChromaSiting::kMpeg2;
  if (n == "center" || n == "jpeg" || n == "mpeg1") return ChromaSiting::kCenter;
  if (n == "topleft" || n == "cosited") return ChromaSiting::kTopLeft;
  return std::nullopt;
}

std::optional<Size> parse_size(std::string_view text) {
  const auto x = text.find_first_of("xX");
  if (x == std::string_view::npos) return std::nullopt;
  Size s;
  auto a = std::from_chars(text.data(), text.data() + x, s.width);
  auto b = std::from_chars(text.data() + x + 1, text.data() + text.size(), s.height);
  if (a.ec != std::errc() || a.ptr != text.data() + x || b.ec != std::errc() ||
      b.ptr != text.data() + text.size() || s.width <= 0 || s.height <= 0 || s.width > 16384 ||
      s.height > 16384)
    return std::nullopt;
  return s;
}

std::string to_string(Size size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

void set_packed_planes(Frame& f, const uint8_t* data) {
  const size_t w = size_t(f.width), h = size_t(f.height), cw = (w + 1) / 2, ch = (h + 1) / 2;
  f.plane[0] = data;
  f.plane[1] = f.plane[2] = nullptr;
  f.stride[1] = f.stride[2] = 0;
  switch (f.format) {
    case PixelFormat::kRGB24:
    case PixelFormat::kBGR24: f.stride[0] = 3 * w; break;
    case PixelFormat::kYUYV: f.stride[0] = 2 * w; break;
    case PixelFormat::kGREY: f.stride[0] = w; break;
    case PixelFormat::kGREY16: f.stride[0] = 2 * w; break;
    case PixelFormat::kMJPEG: f.stride[0] = 0; break;
    case PixelFormat::kNV12:
      f.stride[0] = w;
      f.plane[1] = data + w * h;
      f.stride[1] = 2 * cw;
      break;
    case PixelFormat::kI420:
      f.stride[0] = w;
      f.plane[1] = data + w * h;
      f.plane[2] = f.plane[1] + cw * ch;
      f.stride[1] = f.stride[2] = cw;
      break;
    case PixelFormat::kYUV444:
      f.stride[0] = f.stride[1] = f.stride[2] = w;
      f.plane[1] = data + w * h;
      f.plane[2] = f.plane[1] + w * h;
      break;
  }
}

bool copy_frame_packed(const Frame& f, uint8_t* dst, size_t capacity, Frame* out) {
  *out = f;
  out->buffer_index = -1;
  if (f.format == PixelFormat::kMJPEG) {
    if (f.bytes_used > capacity) return false;
    std::memcpy(dst, f.plane[0], f.bytes_used);
    out->plane[0] = dst;
    return true;
  }
  const size_t need = packed_frame_bytes(f.format, f.width, f.height);
  if (need > capacity) return false;
  out->bytes_used = need;
  set_packed_planes(*out, dst);
  const size_t cw = size_t(f.width + 1) / 2, ch = size_t(f.height + 1) / 2;
  for (int p = 0; p < 3 && out->plane[p]; ++p) {
    size_t row = out->stride[p], rows = size_t(f.height);
    if (p > 0 && (f.format == PixelFormat::kNV12 || f.format == PixelFormat::kI420)) rows = ch;
    if (p > 0 && f.format == PixelFormat::kI420) row = cw;
    uint8_t* d = const_cast<uint8_t*>(out->plane[p]);
    if (f.stride[p] == row) {
      std::memcpy(d, f.plane[p], row * rows);
    } else {
      for (size_t y = 0; y < rows; ++y) std::memcpy(d + y * row, f.plane[p] + y * f.stride[p], row);
    }
  }
  return true;
}

int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

}  // namespace platform
