// A consumer slower than the camera by construction, not by timing: SlowSink takes each frame only
// once the camera has delivered `frames_per_write` more (WatchedSource counts them), so the
// pipeline must drop whatever the queue cannot hold, however fast or slow the machine is. Shared by
// the host pipeline test (a paced synthetic source) and the vm test (the vivid driver).
//
// What it records lets a test check the latest-frame-wins contract exactly:
//   - held frames: the most the pipeline ever had out of the source at once (views of the source's
//     buffers); at most LatestFrameQueue::slots_for(depth), so a V4L2 driver always keeps a buffer;
//   - staleness: the frame taken after a write is never older than the `depth`-th newest frame the
//     camera had delivered when that write ended (the pending frames are the newest ones);
//   - every acquired frame released exactly once.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>

#include "platform/frame_processor.h"
#include "platform/frame_sink.h"
#include "platform/frame_source.h"

namespace qiwarp_test {

// Forwards to a source and counts what passes: acquisitions (in order, with their sequence
// numbers), frames out (acquired, not yet released) and the most ever out at once.
class WatchedSource : public platform::FrameSource {
 public:
  explicit WatchedSource(platform::FrameSource& inner) : inner_(inner) {}
  void configure() override { inner_.configure(); }
  bool configured() const override { return inner_.configured(); }
  void start() override { inner_.start(); }
  platform::AcquireStatus acquire(platform::Frame& f, int timeout_ms) override {
    const platform::AcquireStatus s = inner_.acquire(f, timeout_ms);
    if (s == platform::AcquireStatus::kFrame) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        recent_[acquired_ % recent_.size()] = f.sequence;
        ++acquired_;
        max_out_ = std::max(max_out_, ++out_);
      }
      cv_.notify_all();
    }
    return s;
  }
  void release(const platform::Frame& f) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --out_;
    }
    inner_.release(f);
  }
  void stop() override { inner_.stop(); }
  platform::PixelFormat format() const override { return inner_.format(); }
  platform::Size size() const override { return inner_.size(); }
  std::string describe() const override { return inner_.describe(); }
  std::string notes() const override { return inner_.notes(); }
  bool live() const override { return inner_.live(); }
  int holdable_frames() const override { return inner_.holdable_frames(); }

  // Waits until `count` frames in all were acquired (false after timeout_ms: the camera stalled).
  bool wait_acquired(uint64_t count, int timeout_ms) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] { return acquired_ >= count; });
  }
  uint64_t acquired() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return acquired_;
  }
  // The sequence number of the k-th newest acquisition (0: the newest); k < acquired(), k < 16.
  uint64_t recent_sequence(uint64_t k) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return recent_[(acquired_ - 1 - k) % recent_.size()];
  }
  int out() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return out_;
  }
  int max_out() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return max_out_;
  }

 private:
  platform::FrameSource& inner_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::array<uint64_t, 16> recent_{};
  uint64_t acquired_ = 0;
  int out_ = 0, max_out_ = 0;
};

// Any 8-bit frame in, the same out, untouched: the cost of the run is all in the sink.
class PassThroughProcessor : public platform::FrameProcessor {
 public:
  bool accepts(rt_resample::engine::PixelFormat f) const override { return rt_resample::engine::sample_bytes(f) == 1; }
  platform::FrameFormat prepare(const platform::FrameFormat& input) override { return input; }
  void process(const rt_resample::engine::ConstFrameView&, const rt_resample::engine::FrameView&) override {}
  std::string describe() const override { return "pass-through"; }
};

// Returns from each write only after the source delivered `frames_per_write` more frames.
class SlowSink : public platform::FrameSink {
 public:
  SlowSink(WatchedSource& source, int frames_per_write, int depth)
      : source_(source), frames_per_write_(frames_per_write), depth_(depth) {}
  using FrameSink::open;
  using FrameSink::write;
  void open(const platform::FrameFormat&, double) override {}
  void write(const rt_resample::engine::ConstFrameView&, uint64_t sequence) override {
    if (writes_ > 0 && sequence < oldest_allowed_) ++stale_;
    if (writes_ > 0 && sequence <= last_sequence_) ++out_of_order_;
    last_sequence_ = sequence;
    // The camera's progress, not a clock, makes this consumer slow (a generous bound catches a
    // camera that stopped).
    if (!source_.wait_acquired(source_.acquired() + uint64_t(frames_per_write_), 30000)) ++camera_stalled_;
    // The pending frames are the newest ones: the next frame taken is at least as new as the
    // depth-th newest delivered by now (the newest may not be in the queue yet).
    oldest_allowed_ = source_.recent_sequence(uint64_t(depth_));
    ++writes_;
  }
  std::string describe() const override { return "slow (" + std::to_string(frames_per_write_) + " frames per write)"; }

  uint64_t writes() const { return writes_; }
  uint64_t stale() const { return stale_; }                // frames older than the contract allows
  uint64_t out_of_order() const { return out_of_order_; }  // frames not newer than the previous one
  uint64_t camera_stalled() const { return camera_stalled_; }

 private:
  WatchedSource& source_;
  int frames_per_write_, depth_;
  uint64_t writes_ = 0, stale_ = 0, out_of_order_ = 0, camera_stalled_ = 0;
  uint64_t last_sequence_ = 0, oldest_allowed_ = 0;
};

}  // namespace qiwarp_test
