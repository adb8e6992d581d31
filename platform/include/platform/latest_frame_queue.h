// The bounded hand-over between capture and processing threads: a fixed pool of working images,
// at most `depth` of them pending. When the consumer falls behind, the oldest pending frame is
// recycled for the newest (latest frame wins) and counted as dropped. Nothing is allocated after
// construction.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <vector>

#include "platform/frame.h"

namespace platform {

class FrameSource;

// One captured frame in its capture format: either a view of the source's buffer, held until the
// slot is recycled (holder set: the queue releases it to the holder when the slot is freed or
// reused), or a copy in raw (sources that cannot hold frames; raw is empty otherwise).
// Decoding, when the format needs it, happens on the processing thread.
struct Slot {
  std::vector<uint8_t> raw;
  Frame frame;                      // planes point into raw or into the holder's buffer
  FrameSource* holder = nullptr;    // the source to release frame to
  int64_t copy_ns = 0;              // time the capture thread spent copying it (0 for a view)
  int64_t copy_cpu_ns = 0;          // the same in the capture thread's CPU time
};

class LatestFrameQueue {
 public:
  // depth pending frames + one being filled + one being processed, each of raw_bytes (0 when the
  // slots hold views of the source's buffers).
  LatestFrameQueue(size_t raw_bytes, int depth);
  // Slots in all: depth + 2, the most frames a source must let the pipeline hold at once.
  static int slots_for(int depth) { return depth + 2; }

  // Producer: a slot to fill (never blocks: recycles the oldest pending one when none is free).
  Slot* begin_write();
  // Producer of a pulled source: waits up to timeout_ms for a free slot (nullptr on timeout or
  // once closed) instead of recycling a pending frame.
  Slot* begin_write_wait(int timeout_ms);
  void commit_write(Slot* slot);
  void abort_write(Slot* slot);  // the slot goes back unused

  // Consumer: the oldest pending slot, or nullptr after timeout_ms / once closed and drained.
  Slot* begin_read(int timeout_ms);
  void end_read(Slot* slot);

  void close();  // wakes the consumer; begin_read returns nullptr once nothing is pending
  uint64_t dropped() const;
  int depth() const { return depth_; }

 private:
  void recycle(Slot* slot);  // releases a held frame (mutex_ held)
  mutable std::mutex mutex_;
  std::condition_variable ready_;  // a frame is pending
  std::condition_variable space_;  // a slot was freed
  std::vector<Slot> slots_;
  std::vector<Slot*> free_;     // capacity reserved: never reallocates
  std::vector<Slot*> pending_;  // FIFO, oldest first
  int depth_;
  uint64_t dropped_ = 0;
  bool closed_ = false;
};

}  // namespace platform
