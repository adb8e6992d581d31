// A fixed pool of threads that runs `tasks` numbered jobs and waits for them: task t always does
// the same slice of work whatever thread runs it, so results do not depend on scheduling. Created
// once (prepare); run() allocates nothing.
#pragma once

#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace rt_resample {
namespace engine {
namespace detail {

class WorkerPool {
 public:
  using TaskFn = void (*)(void* context, int task);

  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return int(workers_.size()) + 1; }
  // Runs fn(context, t) for t in [0, tasks) on the pool and the calling thread; returns when all
  // are done.
  void run(int tasks, TaskFn fn, void* context);

 private:
  void work();
  void drain(std::unique_lock<std::mutex>& lock);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  TaskFn fn_ = nullptr;
  void* context_ = nullptr;
  int tasks_ = 0, next_ = 0, finished_ = 0;
  unsigned generation_ = 0;
  bool stop_ = false;
};

}  // namespace detail
}  // namespace engine
}  // namespace rt_resample
