// The live path (prepare_working): the working frame the engine reads is the captured frame itself
// when the engine takes its format (RGB24, BGR24, YUYV, NV12, I420, GREY: a view, no decode and no
// copy); MJPEG is decoded by libturbojpeg straight into I420 planes (full range), YUV444 is
// converted to RGB24 by libyuv.
//
// The RGB path (prepare): converts captured frames (RGB24, BGR24, YUYV, NV12, I420, YUV444, GREY,
// MJPEG) into the interleaved 8-bit working image (RGB, or grey for GREY input) in scalar code
// with the siting-aware bilinear chroma upsampling below: the reference processor's input and the
// tests' truth. FrameEncoder converts working images back into output formats. Everything is
// allocated in prepare*(); decode()/encode() do not allocate.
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

  // The live path. Chooses the working frame for captured frames of `format` at `size`:
  //   RGB24 BGR24 YUYV NV12 I420 GREY  the frame itself (passthrough(): view() it, no decode)
  //   MJPEG                            I420, full range (JPEG's); RGB24 when the size is odd
  //   YUV444                           RGB24 (libyuv, BT.601 in options.range)
  // Throws std::invalid_argument for sizes the format refuses.
  void prepare_working(PixelFormat format, Size size, YuvOptions options = {});
  const FrameFormat& working_format() const { return work_; }
  bool passthrough() const { return passthrough_; }
  // A captured frame of a passthrough format as an engine frame (its own planes and strides).
  static rt_resample::engine::ConstFrameView view(const Frame& frame);
  // Decodes a captured frame into the working frame (MJPEG, YUV444). MJPEG: 4:2:0 JPEG is
  // decompressed into the I420 planes directly; 4:2:2 JPEG's chroma rows are averaged in pairs and
  // grey JPEG gets neutral chroma (both vectorized, libyuv); 4:4:4 JPEG's chroma is averaged 2x2;
  // other subsamplings go through RGB. Throws std::runtime_error on a corrupt MJPEG frame.
  void decode(const Frame& frame, const rt_resample::engine::FrameView& out);

 private:
  struct Jpeg;
  // The JPEG header of an MJPEG frame: its chroma subsampling (TJSAMP_*); throws
  // std::runtime_error for a corrupt frame or one of another size than the stream's.
  int mjpeg_subsampling(const Frame& f);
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
  FrameFormat work_;
  bool passthrough_ = false;
  std::vector<uint8_t> jpeg_scratch_;  // chroma planes / RGB of JPEGs that are not 4:2:0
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
