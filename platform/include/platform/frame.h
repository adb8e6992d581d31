// One captured frame as a source hands it out: a view of memory the source owns until the frame is
// released back to it.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "platform/pixel_format.h"

namespace platform {

struct Frame {
  PixelFormat format = PixelFormat::kRGB24;
  int width = 0;
  int height = 0;
  // Up to three planes (YUV planar formats); unused planes are nullptr. Strides in bytes.
  const uint8_t* plane[3] = {nullptr, nullptr, nullptr};
  size_t stride[3] = {0, 0, 0};
  size_t bytes_used = 0;     // payload bytes (what MJPEG decoding reads)
  uint64_t sequence = 0;     // the source's frame counter (V4L2: the driver's sequence field)
  int64_t capture_ns = 0;    // CLOCK_MONOTONIC time the frame was captured
  int buffer_index = -1;     // the source's buffer slot, for release()
};

// Points frame.plane/stride at a tightly packed buffer of frame.format, width and height (planes one
// after the other, as packed_frame_bytes() counts them).
void set_packed_planes(Frame& frame, const uint8_t* data);

// Copies a frame's planes tightly packed into dst (capacity bytes) and describes the copy in *out
// (same format, size, sequence, time; planes into dst). MJPEG copies bytes_used. Returns false when
// the frame does not fit.
bool copy_frame_packed(const Frame& frame, uint8_t* dst, size_t capacity, Frame* out);

// The buffers of a source that fills a ring of N and lets its caller hold up to N - 1 frames
// (FrameSource::holdable_frames()): take() picks a buffer nobody holds, give() (from release(),
// any thread) frees it again. A caller that holds more than N - 1 gets the buffer of frame n % N.
template <int N>
class HeldBuffers {
 public:
  int take(uint64_t n) {
    for (int i = 0; i < N; ++i) {
      const int k = int((n + uint64_t(i)) % N);
      bool free = false;
      if (held_[k].compare_exchange_strong(free, true)) return k;
    }
    return int(n % N);
  }
  void give(int k) {
    if (k >= 0 && k < N) held_[k].store(false);
  }
  void reset() {
    for (auto& h : held_) h.store(false);
  }

 private:
  std::atomic<bool> held_[N]{};
};

// Nanoseconds on CLOCK_MONOTONIC (the clock V4L2 and libcamera timestamp frames with).
int64_t monotonic_ns();

}  // namespace platform
