// The sink interface: where processed frames go (V4L2 output, Y4M, PNG sequence, null).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "platform/pixel_format.h"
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
  // Called once before the first frame with the processed image format; allocates everything the
  // sink needs. Throws SinkError.
  virtual void open(const ImageFormat& format, double fps) = 0;
  // Writes one processed frame (interleaved RGB or grey, as open() announced). Throws SinkError
  // (SinkClosed when the consumer went away).
  virtual void write(rt_resample::ImageView<const uint8_t> image, uint64_t sequence) = 0;
  virtual void close() {}
  virtual std::string describe() const = 0;
};

// Discards frames (measures the pipeline alone).
class NullSink : public FrameSink {
 public:
  void open(const ImageFormat&, double) override {}
  void write(rt_resample::ImageView<const uint8_t>, uint64_t) override {}
  std::string describe() const override { return "null"; }
};

}  // namespace platform
