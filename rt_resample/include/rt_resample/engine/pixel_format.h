// Frame layouts the real-time engine reads and writes (output in the same format as the input).
//
//   kGray8   one byte per pixel
//   kRgb24   R,G,B bytes            kBgr24  B,G,R bytes (resampled exactly like kRgb24)
//   kRgba32  R,G,B,A bytes (alpha is resampled like a colour channel)
//   kYuyv    Y0 U Y1 V bytes, 4:2:2: chroma at half width, co-sited with the even luma samples
//   kNv12    a Y plane, then a plane of interleaved U,V bytes at half width and half height, 4:2:0
//            with MPEG-2 siting (co-sited horizontally, centred vertically between two luma rows)
//   kGray16  one native-endian uint16 per pixel
//   kGrayF32 one native-endian float32 per pixel (float path only: read into the float prefilter
//            as they are, written unrounded and unclamped; rows 4-byte aligned)
//   kI420    three planes: Y, then U and V at half width and half height, 4:2:0 with MPEG-2 siting
//            like kNv12 (the same chroma grid; only the U and V samples live in two planes)
// Planar chroma is resampled on its own grid: the luma map is carried to chroma coordinates with
// the format's siting (see docs/engine.md), never by resampling chroma at luma resolution.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace rt_resample {
namespace engine {

// New formats are appended, so the values of the existing ones keep their meaning.
enum class PixelFormat { kGray8, kRgb24, kBgr24, kRgba32, kYuyv, kNv12, kGray16, kGrayF32, kI420 };

// "gray8", "rgb24", "bgr24", "rgba32", "yuyv", "nv12", "gray16", "grayf32", "i420".
const char* pixel_format_name(PixelFormat format);
// The names above (any case, also "grey", "gray", "grey8", "grey16", "greyf32", "yu12"); false for an
// unknown name.
bool parse_pixel_format(std::string_view name, PixelFormat* format);

// Bytes per sample element (2 for kGray16, 4 for kGrayF32, else 1).
int sample_bytes(PixelFormat format);

// Width/height restrictions of the format: empty when w x h is valid, else why not (YUYV needs an
// even width, NV12 and I420 an even width and height).
const char* frame_size_problem(PixelFormat format, int width, int height);

// A frame: plane[0] (all formats), plane[1] (NV12's UV plane, I420's U plane) and plane[2] (I420's
// V plane). Strides are in bytes; a row of plane p starts at plane[p] + y * stride[p].
template <typename Byte>
struct BasicFrameView {
  PixelFormat format = PixelFormat::kGray8;
  int width = 0;
  int height = 0;
  Byte* plane[3] = {nullptr, nullptr, nullptr};
  std::ptrdiff_t stride[3] = {0, 0, 0};
};

// Planes a format uses (1, 2 for kNv12, 3 for kI420).
int plane_count(PixelFormat format);
using FrameView = BasicFrameView<uint8_t>;
using ConstFrameView = BasicFrameView<const uint8_t>;

inline ConstFrameView as_const(const FrameView& f) {
  ConstFrameView c;
  c.format = f.format;
  c.width = f.width;
  c.height = f.height;
  for (int p = 0; p < 3; ++p) {
    c.plane[p] = f.plane[p];
    c.stride[p] = f.stride[p];
  }
  return c;
}

// Bytes of a tightly packed frame (planes back to back, no row padding).
std::size_t packed_frame_bytes(PixelFormat format, int width, int height);

// The tightly packed layout of a frame stored at `data` (packed_frame_bytes of it).
FrameView packed_frame(PixelFormat format, int width, int height, uint8_t* data);
ConstFrameView packed_frame(PixelFormat format, int width, int height, const uint8_t* data);

}  // namespace engine
}  // namespace rt_resample
