#include "src/engine/worker_pool.h"

namespace rt_resample {
namespace engine {
namespace detail {

WorkerPool::WorkerPool(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkerPool::drain(std::unique_lock<std::mutex>& lock) {
  // Takes tasks (lock held on entry and exit) until none is left.
  while (next_ < tasks_) {
    const int t = next_++;
    lock.unlock();
    fn_(context_, t);
    lock.lock();
    if (++finished_ == tasks_) done_.notify_all();
  }
}

void WorkerPool::work() {
  unsigned seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    drain(lock);
  }
}

void WorkerPool::run(int tasks, TaskFn fn, void* context) {
  if (tasks <= 0) return;
  if (workers_.empty()) {
    for (int t = 0; t < tasks; ++t) fn(context, t);
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  fn_ = fn;
  context_ = context;
  tasks_ = tasks;
  next_ = 0;
  finished_ = 0;
  ++generation_;
  wake_.notify_all();
  drain(lock);
  done_.wait(lock, [&] { return finished_ == tasks_; });
}

}  // namespace detail
}  // namespace engine
}  // namespace rt_resample
