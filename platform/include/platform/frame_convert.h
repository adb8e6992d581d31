// Conversions between the frames the pipeline carries, where a sink needs another format than the
// working one (PNG: RGB; Y4M: planar; a V4L2 output device without the working format). All of
// them are vectorized: libyuv's row functions (SSSE3/AVX2 on x86, NEON on Arm). Buffers are
// allocated in prepare(); convert() does not allocate.
//
// Y'CbCr <-> RGB is BT.601 in the frame's range (FrameFormat::range). YUV -> RGB upsamples chroma
// by repeating it (libyuv's point upsampling: its bilinear variants allocate per call); RGB -> YUV
// averages 2x2 (4:2:0) like libyuv does. RGB24 <-> BGR24 and plane copies are exact.
#pragma once

#include <cstdint>
#include <vector>

#include "platform/pixel_format.h"
#include "rt_resample/engine/pixel_format.h"

namespace platform {

class FrameConverter {
 public:
  // From and to kGray8, kRgb24, kBgr24, kYuyv, kNv12, kI420 (any pair; gray to YUV gives neutral
  // chroma, YUV to gray keeps Y, RGB to gray is full-range BT.601 luma); kGray16 to itself and to
  // kGray8 (the high byte).
  static bool can_convert(rt_resample::engine::PixelFormat from, rt_resample::engine::PixelFormat to);
  // Throws std::invalid_argument for a pair it cannot convert or a size the target refuses.
  void prepare(const FrameFormat& input, rt_resample::engine::PixelFormat output);
  const FrameFormat& input() const { return in_; }
  FrameFormat output() const { return {out_, in_.width, in_.height, in_.range}; }
  // in: input(); out: output(). No allocation.
  void convert(const rt_resample::engine::ConstFrameView& in, const rt_resample::engine::FrameView& out);

 private:
  void to_i420(const rt_resample::engine::ConstFrameView& in, const rt_resample::engine::FrameView& out);
  FrameFormat in_;
  rt_resample::engine::PixelFormat out_ = rt_resample::engine::PixelFormat::kRgb24;
  std::vector<uint8_t> scratch_;  // an I420 / I422 frame for the two-step conversions
};

// Writes a YUYV frame as planar 4:2:2 (Y, U, V planes, Y4M's C422) into dst, tightly packed.
void yuyv_to_i422(const rt_resample::engine::ConstFrameView& in, uint8_t* dst);

}  // namespace platform
