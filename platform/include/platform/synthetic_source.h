// The synthetic source: a moving high-frequency test pattern with known content, the embedded
// default when there is no camera. Unpaced (as fast as the consumer takes frames) unless an fps is
// requested.
//
// Content of frame n at pixel (x, y), channel c, in RGB24 (see synthetic_pattern_value): a pattern
// of period 64 px scrolling right by 3 px per frame: checkerboards of 1, 2 and 4 px cells, fine
// gratings and smooth colour gradients; rows 0..7 carry n as 32 bits of 8-px black/white cells,
// most significant first, so a test can read the frame number back from any output.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "platform/frame_decoder.h"
#include "platform/frame_source.h"

namespace platform {

// The value the source writes at (x, y, c) of frame n (RGB order; GREY uses channel 1, GREY16 that
// value * 257).
uint8_t synthetic_pattern_value(int x, int y, int c, uint64_t n);
// Reads a frame number back from the code in rows 0..7 of an RGB or grey image (-1 when the cells
// are not clearly black and white).
int64_t read_synthetic_frame_number(const uint8_t* row, int width, int channels);

class SyntheticSource : public FrameSource {
 public:
  static constexpr Size kDefaultSize{1280, 720};
  explicit SyntheticSource(SourceRequest request);
  void start() override;
  AcquireStatus acquire(Frame& frame, int timeout_ms) override;
  void release(const Frame& frame) override { held_.give(frame.buffer_index); }
  void stop() override {}
  PixelFormat format() const override { return format_; }
  Size size() const override { return size_; }
  std::string describe() const override;
  std::string notes() const override { return notes_; }
  bool live() const override { return request_.fps > 0; }
  // Frames are generated into a ring of kRing buffers, each reused only once released.
  static constexpr int kRing = 4;
  int holdable_frames() const override { return kRing - 1; }

 private:
  SourceRequest request_;
  PixelFormat format_ = PixelFormat::kRGB24;
  Size size_;
  int channels_ = 3;
  std::vector<uint8_t> tile_;   // the pattern, one period wider than the frame
  std::vector<uint8_t> frame_[kRing];  // RGB24 / GREY (the ring, or [0] as the encoder's input)
  FrameEncoder encoder_;               // for the other formats
  std::vector<uint8_t> encoded_[kRing];
  HeldBuffers<kRing> held_;
  size_t tile_stride_ = 0;
  uint64_t next_ = 0;
  int64_t next_due_ns_ = 0;
  std::string notes_;
};

}  // namespace platform
