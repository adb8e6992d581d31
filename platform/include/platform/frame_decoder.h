// Converts captured frames (RGB24, BGR24, YUYV, NV12, I420, YUV444, GREY, MJPEG) into the
// interleaved 8-bit working image (RGB, or grey for GREY input), and working images back into
// output formats. Everything is allocated in prepare(); decode()/encode() do not allocate.
//
// Y'CbCr is BT.601; limited range (16..235 / 16..240) unless told otherwise. 4:2:0 chroma is
// upsampled bilinearly from the sample positions its siting defines; 4:2:2 (YUYV) is co-sited.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "platform/frame.h"
#include "platform/pixel_format.h"
#include "rt_resample/image.h"

namespace platform {

struct YuvOptions {
  ChromaSiting siting = ChromaSiting::kMpeg2;
  YuvRange range = YuvRange::kLimited;
};

class FrameDecoder {
 public:
  FrameDecoder();
  ~FrameDecoder();
  FrameDecoder(const FrameDecoder&) = delete;
  FrameDecoder& operator=(const FrameDecoder&) = delete;

  // Prepares for frames of `format` at `size`; the working image has working_channels(format)
  // channels (MJPEG: 3). Throws std::invalid_argument for odd sizes where the format needs even.
  void prepare(PixelFormat format, Size size, YuvOptions options = {});
  ImageFormat output_format() const { return out_; }
  // Writes the working image; throws std::runtime_error on a corrupt MJPEG frame.
  void decode(const Frame& frame, rt_resample::ImageView<uint8_t> out);

 private:
  struct Jpeg;
  void decode_420(const uint8_t* y, size_t y_stride, const uint8_t* u, const uint8_t* v,
                  size_t c_stride, int c_step, rt_resample::ImageView<uint8_t> out);
  PixelFormat format_ = PixelFormat::kRGB24;
  Size size_;
  YuvOptions options_;
  ImageFormat out_;
  // Bilinear chroma upsampling: for luma column x the two chroma columns and the weight (in 1/4)
  // of the second; same for rows.
  std::vector<int> col0_, col1_, colw_, row0_, row1_, roww_;
  std::vector<int> chroma_row_;  // one row of vertically interpolated U,V (in 1/4), 4:2:0
  // yuv_to_rgb's 16.16 products by sample value (the rounding constant folded into luma), so a
  // pixel costs five lookups, three adds and three clamps.
  int32_t ty_[256], trv_[256], tgu_[256], tgv_[256], tbu_[256];
  void put_rgb(int y, int u, int v, uint8_t* rgb) const;
  std::unique_ptr<Jpeg> jpeg_;
};

// Converts working images to an output pixel format (RGB24, BGR24, YUYV, GREY, YUV444, I420).
class FrameEncoder {
 public:
  // Throws std::invalid_argument when `format` cannot be made from `input`.
  void prepare(const ImageFormat& input, PixelFormat format, YuvOptions options = {});
  PixelFormat format() const { return format_; }
  size_t frame_bytes() const { return bytes_; }
  // Writes frame_bytes() tightly packed bytes to dst (planes one after the other).
  void encode(rt_resample::ImageView<const uint8_t> in, uint8_t* dst) const;

 private:
  ImageFormat in_;
  PixelFormat format_ = PixelFormat::kRGB24;
  YuvOptions options_;
  size_t bytes_ = 0;
};

// BT.601 conversions of one pixel, the definitions decode/encode follow (exposed for tests).
void yuv_to_rgb(int y, int u, int v, YuvRange range, uint8_t rgb[3]);
void rgb_to_yuv(int r, int g, int b, YuvRange range, uint8_t yuv[3]);

}  // namespace platform
