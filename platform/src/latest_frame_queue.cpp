#include "platform/latest_frame_queue.h"

#include <stdexcept>

#include "platform/frame_source.h"

namespace platform {

LatestFrameQueue::LatestFrameQueue(size_t raw_bytes, int depth) : depth_(depth) {
  if (depth < 1) throw std::invalid_argument("queue depth must be at least 1");
  slots_.resize(size_t(depth) + 2);
  for (auto& s : slots_) s.raw.assign(raw_bytes, 0);
  free_.reserve(slots_.size());
  pending_.reserve(slots_.size());
  for (auto& s : slots_) free_.push_back(&s);
}

void LatestFrameQueue::recycle(Slot* s) {
  if (s->holder) {
    s->holder->release(s->frame);
    s->holder = nullptr;
  }
  s->copy_ns = 0;
  s->copy_cpu_ns = 0;
}

Slot* LatestFrameQueue::begin_write() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!free_.empty()) {
    Slot* s = free_.back();
    free_.pop_back();
    return s;
  }
  // Consumer is behind: the oldest pending frame makes room for the newest.
  Slot* s = pending_.front();
  pending_.erase(pending_.begin());
  ++dropped_;
  recycle(s);
  return s;
}

Slot* LatestFrameQueue::begin_write_wait(int timeout_ms) {
  std::unique_lock<std::mutex> lock(mutex_);
  // A slot is free when fewer than depth frames are pending besides the one being processed.
  space_.wait_for(lock, std::chrono::milliseconds(timeout_ms),
                  [&] { return closed_ || (!free_.empty() && int(pending_.size()) < depth_); });
  if (closed_ || free_.empty() || int(pending_.size()) >= depth_) return nullptr;
  Slot* s = free_.back();
  free_.pop_back();
  return s;
}

void LatestFrameQueue::commit_write(Slot* slot) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (int(pending_.size()) == depth_) {  // full: drop the oldest
      recycle(pending_.front());
      free_.push_back(pending_.front());
      pending_.erase(pending_.begin());
      ++dropped_;
    }
    pending_.push_back(slot);
  }
  ready_.notify_one();
}

void LatestFrameQueue::abort_write(Slot* slot) {
  std::lock_guard<std::mutex> lock(mutex_);
  recycle(slot);
  free_.push_back(slot);
}

Slot* LatestFrameQueue::begin_read(int timeout_ms) {
  std::unique_lock<std::mutex> lock(mutex_);
  ready_.wait_for(lock, std::chrono::milliseconds(timeout_ms),
                  [&] { return !pending_.empty() || closed_; });
  if (pending_.empty()) return nullptr;
  Slot* s = pending_.front();
  pending_.erase(pending_.begin());
  return s;
}

void LatestFrameQueue::end_read(Slot* slot) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    recycle(slot);
    free_.push_back(slot);
  }
  space_.notify_one();
}

void LatestFrameQueue::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
  space_.notify_all();
}

uint64_t LatestFrameQueue::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

}  // namespace platform
