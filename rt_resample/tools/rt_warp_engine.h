// rt-warp's real-time engine path: rt_resample's engine stages (engine/stages.h: the float
// prefilter into padded coefficient planes, the static map's gather-and-weight) driven for one
// still image, with the memory of a 12 MP photo in mind:
//
// - the map is never held whole as doubles (16 B/px): it is evaluated band by band (kBandRows
//   output rows), each band turned into a StaticMap (~6 B/px) and gathered at once; the bands are
//   kept only when the same map is applied again (--repeat);
// - the padding of the coefficient planes (how far the map reaches outside the image, which only
//   decides which pixels take the scalar exception path) comes from a sparse sample of the map:
//   every 16th output row and the first and last columns;
// - each channel is prefiltered from a planar copy made in a per-thread buffer (the prefilter's
//   vector loads want planar rows), so the interleaved input can be released after the prefilter.
//
// Results do not depend on the thread count: every channel is prefiltered by one call, every band
// is built and gathered by one call with the same arithmetic, whichever thread takes it.
// This is a header of rt_warp_main.cpp only (one translation unit).
#pragma once

#include <sys/mman.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rt_resample/engine/stages.h"
#include "rt_resample/engine/static_map.h"
#include "rt_resample/kernel_def.h"
#include "rt_resample/kernels.h"
#include "rt_resample/warps.h"

namespace rt_warp {

// A zeroed, 256-byte aligned array (the prefilter writes planes with aligned streaming stores).
template <typename T>
class AlignedArray {
 public:
  AlignedArray() = default;
  explicit AlignedArray(std::size_t n) { reset(n); }
  ~AlignedArray() { std::free(p_); }
  AlignedArray(AlignedArray&& o) noexcept : p_(o.p_), n_(o.n_) { o.p_ = nullptr, o.n_ = 0; }
  AlignedArray& operator=(AlignedArray&& o) noexcept {
    std::swap(p_, o.p_);
    std::swap(n_, o.n_);
    return *this;
  }
  void reset(std::size_t n) {
    std::free(p_);
    p_ = nullptr;
    n_ = 0;
    if (n == 0) return;
    // Large arrays (the coefficient planes, tens of MB each) on 2 MB pages where the kernel does
    // transparent huge pages on request: first-touch page faults of 4 kB pages took ~20 % of a
    // 12 MP run's CPU time (measured with perf in a VM).
    const bool huge = n * sizeof(T) >= (std::size_t(8) << 20);
    const std::size_t align = huge ? std::size_t(2) << 20 : 256;
    const std::size_t bytes = (n * sizeof(T) + align - 1) / align * align;
    p_ = static_cast<T*>(std::aligned_alloc(align, bytes));
    if (!p_) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    if (huge) (void)::madvise(static_cast<void*>(p_), bytes, MADV_HUGEPAGE);
#endif
    std::memset(static_cast<void*>(p_), 0, bytes);
    n_ = n;
  }
  T* get() const { return p_; }
  std::size_t size() const { return n_; }

 private:
  T* p_ = nullptr;
  std::size_t n_ = 0;
};

// fn(task, worker) for every task in [0, tasks), taken in order from a shared counter by
// min(threads, tasks) workers (the calling thread is worker 0). The first exception is rethrown.
inline void parallel_for(int tasks, int threads, const std::function<void(int, int)>& fn) {
  const int workers = std::max(1, std::min(threads, tasks));
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](int worker) {
    for (;;) {
      const int t = next.fetch_add(1);
      if (t >= tasks) return;
      try {
        fn(t, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(tasks);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// Why the engine cannot run this warp ("" when it can).
inline std::string engine_refusal(const rt_resample::KernelDef& kernel, int in_w, int in_h, int out_w, int out_h,
                                  int channels) {
  if (!rt_resample::validate_kernel(kernel).empty()) return rt_resample::validate_kernel(kernel);
  if (kernel.degree > 15 || kernel.support > 16) return "kernels up to 16 taps and degree 15";
  if (std::max({in_w, in_h, out_w, out_h}) > 16000) return "images up to 16000 x 16000";
  if (channels < 1 || channels > 4) return "1 to 4 channels";
  return "";
}

class EngineWarp {
 public:
  static constexpr int kBandRows = 32;

  EngineWarp(const rt_resample::KernelDef& kernel, rt_resample::BorderSpec border, int threads)
      : kernel_(&kernel), border_(border), threads_(std::max(1, threads)), gk_(kernel) {}

  // The grids and the map of one step: in_w x in_h input, out_w x out_h output, f: output pixel ->
  // input position. keep_maps: keep the bands' static maps for later gather() calls.
  void prepare(int in_w, int in_h, int out_w, int out_h, rt_resample::PointMap f, bool keep_maps) {
    in_w_ = in_w, in_h_ = in_h, out_w_ = out_w, out_h_ = out_h;
    f_ = std::move(f);
    keep_maps_ = keep_maps;
    maps_.clear();
    maps_.resize(std::size_t((out_h + kBandRows - 1) / kBandRows));
    have_maps_ = false;
    next_prebuild_ = 0;
    // Sparse sample for the padding: every 16th row, the last row, and the end columns of all rows.
    rt_resample::CoordMap sample;
    auto add = [&](int i, int j) {
      const rt_resample::Point2 p = f_({double(i), double(j)});
      if (std::isfinite(p.x) && std::isfinite(p.y)) sample.x.push_back(p.x), sample.y.push_back(p.y);
    };
    for (int j = 0; j < out_h; j += 16)
      for (int i = 0; i < out_w; ++i) add(i, j);
    for (int i = 0; i < out_w; ++i) add(i, out_h - 1);
    for (int j = 0; j < out_h; ++j) add(0, j), add(out_w - 1, j);
    sample.width = int(sample.x.size());
    sample.height = 1;
    layout_ = rt_resample::engine::plane_layout_for(in_w, in_h, kernel_->support, &sample);
    // The two line plans on two threads: each measures its operator gains on 1024-sample probes
    // (~0.1 s of CPU for lines over 1024 samples), which is most of this function's time.
    std::exception_ptr cols_error;
    std::thread cols_thread([&] {
      try {
        cols_ = rt_resample::engine::LinePlan(*kernel_, in_h, border_.mode);
      } catch (...) {
        cols_error = std::current_exception();
      }
    });
    try {
      rows_ = rt_resample::engine::LinePlan(*kernel_, in_w, border_.mode);
    } catch (...) {
      cols_thread.join();
      throw;
    }
    cols_thread.join();
    if (cols_error) std::rethrow_exception(cols_error);
    lanes_ = rt_resample::engine::vector_lanes32();
  }

  // Builds the static maps of the first bands, in order, until `stop` is set or all are built
  // (work for a core that would idle: while the image decodes, or while the last channels are
  // prefiltered). Any number of threads may call it at once; gather() uses what was built.
  void prebuild_maps(const std::atomic<bool>& stop) {
    while (!stop.load(std::memory_order_relaxed)) {
      const int b = next_prebuild_.fetch_add(1);
      if (b >= int(maps_.size())) return;
      const int j0 = b * kBandRows;
      maps_[std::size_t(b)] = build_band(j0, std::min(out_h_, j0 + kBandRows));
    }
  }

  // Prefilters `channels` channels into coefficient planes. source(c, worker, buffer) returns channel
  // c's samples; it may copy them into *buffer (the worker's, grown as needed) and point there.
  void prefilter(int channels,
                 const std::function<rt_resample::engine::ChannelSource(int, int, AlignedArray<uint8_t>*)>& source) {
    planes_.clear();
    for (int c = 0; c < channels; ++c) planes_.emplace_back(layout_.elements());
    const std::size_t scratch = rt_resample::engine::prefilter_scratch_elements(layout_, cols_, lanes_);
    // Per worker (any worker may take a channel), allocated by the first channel it takes.
    std::vector<AlignedArray<float>> work(static_cast<std::size_t>(threads_));
    std::vector<AlignedArray<uint8_t>> buffers(work.size());
    // A worker left without a channel builds maps until the last channel is done.
    std::atomic<int> left{channels};
    std::atomic<bool> all_done{false};
    const int workers = std::min(threads_, channels);
    parallel_for(channels + (have_maps_ ? 0 : workers), threads_, [&](int t, int w) {
      if (t >= channels) {
        prebuild_maps(all_done);
        return;
      }
      if (!work[w].get()) work[w].reset(scratch);
      const rt_resample::engine::ChannelSource src = source(t, w, &buffers[w]);
      rt_resample::engine::prefilter_f32(src, rows_, cols_, layout_, planes_[t].get(), work[w].get());
      if (left.fetch_sub(1) == 1) all_done.store(true);
    });
  }

  // Every output row: sink(j, rows, worker) receives row j's float values, rows[c][0..out_w), one
  // pointer per channel (scratch of the worker: the sink may change them).
  void gather(const std::function<void(int, float* const*, int)>& sink) {
    const int channels = int(planes_.size());
    const int bands = (out_h_ + kBandRows - 1) / kBandRows;
    const int workers = std::max(1, std::min(threads_, bands));
    const std::size_t row_cap = std::size_t(out_w_) + 64;
    std::vector<AlignedArray<float>> rowbuf(std::size_t(workers) * channels);
    for (auto& r : rowbuf) r.reset(row_cap);
    std::vector<double> map_s(std::size_t(workers), 0.0), gather_s(std::size_t(workers), 0.0);
    const float* planes[8];
    for (int c = 0; c < channels; ++c) planes[c] = planes_[c].get();
    parallel_for(bands, threads_, [&](int b, int w) {
      using Clock = std::chrono::steady_clock;
      const auto t0 = Clock::now();
      const int j0 = b * kBandRows, j1 = std::min(out_h_, j0 + kBandRows);
      // The band's map: built before (kept, or prebuilt while a core was idle) or now.
      rt_resample::engine::StaticMap& slot = maps_[std::size_t(b)];
      if (slot.width() == 0) slot = build_band(j0, j1);
      const rt_resample::engine::StaticMap* map = &slot;
      const auto t1 = Clock::now();
      float* rows[8];
      for (int c = 0; c < channels; ++c) rows[c] = rowbuf[std::size_t(w) * channels + c].get();
      for (int j = j0; j < j1; ++j) {
        rt_resample::engine::gather_row_f32(planes, channels, *map, gk_, border_, j - j0, rows);
        sink(j, rows, w);
      }
      if (!keep_maps_) slot = rt_resample::engine::StaticMap();  // a single use: free it now
      map_s[std::size_t(w)] += std::chrono::duration<double>(t1 - t0).count();
      gather_s[std::size_t(w)] += std::chrono::duration<double>(Clock::now() - t1).count();
    });
    have_maps_ = keep_maps_;
    map_thread_s = gather_thread_s = 0;
    for (int w = 0; w < workers; ++w) map_thread_s += map_s[std::size_t(w)], gather_thread_s += gather_s[std::size_t(w)];
  }

  void release_planes() { planes_.clear(); }
  std::size_t plane_bytes() const { return planes_.size() * layout_.elements() * sizeof(float); }
  std::size_t kept_map_bytes() const {
    std::size_t b = 0;
    for (const auto& m : maps_) b += m.bytes();
    return b;
  }
  int threads() const { return threads_; }
  bool has_maps() const { return have_maps_; }

  // Thread time of the last gather() (summed over the workers): building the band maps, and the
  // gather-and-weight with the sink.
  double map_thread_s = 0, gather_thread_s = 0;

 private:
  rt_resample::engine::StaticMap build_band(int j0, int j1) const {
    rt_resample::CoordMap m;
    m.width = out_w_;
    m.height = j1 - j0;
    m.x.resize(std::size_t(m.width) * m.height);
    m.y.resize(m.x.size());
    std::size_t k = 0;
    for (int j = j0; j < j1; ++j)
      for (int i = 0; i < out_w_; ++i, ++k) {
        const rt_resample::Point2 p = f_({double(i), double(j)});
        if (!std::isfinite(p.x) || !std::isfinite(p.y))
          throw std::invalid_argument("map coordinate of output pixel (" + std::to_string(i) + ", " +
                                      std::to_string(j) + ") is not finite");
        m.x[k] = p.x;
        m.y[k] = p.y;
      }
    rt_resample::engine::StaticMap s(m, kernel_->support, layout_, border_);
    s.plan_tiles(lanes_);
    return s;
  }

  const rt_resample::KernelDef* kernel_;
  rt_resample::BorderSpec border_;
  int threads_;
  rt_resample::engine::GatherKernel gk_;
  int in_w_ = 0, in_h_ = 0, out_w_ = 0, out_h_ = 0, lanes_ = 0;
  rt_resample::PointMap f_;
  bool keep_maps_ = false;
  rt_resample::engine::PlaneLayout layout_;
  rt_resample::engine::LinePlan rows_, cols_;
  std::vector<AlignedArray<float>> planes_;
  std::vector<rt_resample::engine::StaticMap> maps_;  // per band; width() == 0: not built
  bool have_maps_ = false;                             // every band's map is kept from before
  std::atomic<int> next_prebuild_{0};
};

}  // namespace rt_warp
