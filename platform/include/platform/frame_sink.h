// The sink interface: where processed frames go (V4L2 output, Y4M, PNG sequence, null). Frames are
// the engine's; a sink takes every working format the pipeline produces (kGray8, kRgb24, kBgr24,
// kYuyv, kNv12, kI420), as it is when its output can carry it, else converted (vectorized, see
// frame_convert.h).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "platform/pixel_format.h"
#include "rt_resample/engine/pixel_format.h"
#include "rt_resample/image.h"

namespace platform {

class SinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A consumer that has gone away (the pipe reader exited): a clean end, not a failure.
class SinkClosed : public SinkError {
 public:
  using SinkError::SinkError;
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Called once before the first frame with the processed frame format; allocates everything the
  // sink needs. Throws SinkError.
  virtual void open(const FrameFormat& format, double fps) = 0;
  // Writes one processed frame (of the format open() announced). Throws SinkError (SinkClosed when
  // the consumer went away). No allocation in the sinks that stream (V4L2, Y4M, null).
  virtual void write(const rt_resample::engine::ConstFrameView& frame, uint64_t sequence) = 0;
  virtual void close() {}
  // Ends a failed run (the pipeline calls it instead of close() after an error): a sink writing a
  // file removes what it wrote instead of finishing it (default: close()).
  virtual void abort() { close(); }
  virtual std::string describe() const = 0;

  // Interleaved 8-bit images: 1 channel is kGray8, 3 channels kRgb24.
  void open(const ImageFormat& format, double fps) { open(frame_format_of(format), fps); }
  void write(rt_resample::ImageView<const uint8_t> image, uint64_t sequence) { write(frame_of(image), sequence); }
};

// Discards frames (measures the pipeline alone).
class NullSink : public FrameSink {
 public:
  using FrameSink::open;
  using FrameSink::write;
  void open(const FrameFormat&, double) override {}
  void write(const rt_resample::engine::ConstFrameView&, uint64_t) override {}
  std::string describe() const override { return "null"; }
};

}  // namespace platform
