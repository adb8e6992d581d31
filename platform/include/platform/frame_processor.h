// The processing stage between source and sink: prepare once, then process every frame without
// allocating. Frames are the engine's (rt_resample::engine::FrameView): a captured buffer goes in
// as a view of its planes, whatever its format.
#pragma once

#include <cstdint>
#include <string>

#include "platform/pixel_format.h"
#include "rt_resample/engine/pixel_format.h"
#include "rt_resample/image.h"

namespace platform {

class FrameProcessor {
 public:
  virtual ~FrameProcessor() = default;
  // Whether prepare() takes input frames of this format (the pipeline falls back to decoding to
  // RGB24 / GREY for a processor that does not take the capture format).
  virtual bool accepts(rt_resample::engine::PixelFormat format) const = 0;
  // Allocates maps and buffers for input frames of `input`; returns the output frame format (the
  // input's pixel format at the warp's output size). Throws std::invalid_argument when the input
  // cannot be processed (e.g. the calibration was made for another size), with a message that says
  // what to change.
  virtual FrameFormat prepare(const FrameFormat& input) = 0;
  // in: the prepared input format, out: the format prepare() returned. No allocation.
  virtual void process(const rt_resample::engine::ConstFrameView& in, const rt_resample::engine::FrameView& out) = 0;
  // What it does, e.g. "undistort (calib.yml) sacht-cubic, engine AVX2 fixed-point".
  virtual std::string describe() const = 0;

  // Interleaved 8-bit images: 1 channel is kGray8, 3 channels kRgb24.
  ImageFormat prepare(const ImageFormat& input) { return image_format_of(prepare(frame_format_of(input))); }
  void process(rt_resample::ImageView<const uint8_t> in, rt_resample::ImageView<uint8_t> out) {
    process(frame_of(in), frame_of(out));
  }
};

}  // namespace platform
