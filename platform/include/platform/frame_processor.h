// The processing stage between source and sink: prepare once, then process every frame without
// allocating.
#pragma once

#include <cstdint>
#include <string>

#include "platform/pixel_format.h"
#include "rt_resample/image.h"

namespace platform {

class FrameProcessor {
 public:
  virtual ~FrameProcessor() = default;
  // Allocates maps and buffers for input images of `input`; returns the output image format.
  // Throws std::invalid_argument when the input cannot be processed (e.g. the calibration was made
  // for another size), with a message that says what to change.
  virtual ImageFormat prepare(const ImageFormat& input) = 0;
  // in: input.width x input.height, out: the format prepare() returned. No allocation.
  virtual void process(rt_resample::ImageView<const uint8_t> in,
                       rt_resample::ImageView<uint8_t> out) = 0;
  // What it does, e.g. "undistort (calib.yml) sacht-cubic, engine AVX2 fixed-point".
  virtual std::string describe() const = 0;
};

}  // namespace platform
