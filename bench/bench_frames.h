// What rt-bench (bench/speed) and rt-quality (bench/quality, the engine column of the kernel
// table) share to time rt_resample's real-time engine: the 1080p test maps and frame, and the
// median of per-frame wall and thread-CPU times after a warm-up. Header-only; namespace
// qiwarp_bench.
#pragma once

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "rt_resample/camera_model.h"
#include "rt_resample/engine/pixel_format.h"
#include "rt_resample/warps.h"

namespace qiwarp_bench {

// The maps of rt-bench at w x h: "undistort" (the 1080p camera K = [1400 0 960; 0 1400 540; 0 0 1],
// D = [-0.28, 0.09, 0.001, -0.0005, -0.01], scaled to other sizes) and "rotate7" (a 7 degree
// rotation about the centre). Throws std::invalid_argument for another name.
inline rt_resample::CoordMap make_map(const std::string& name, int w, int h) {
  using namespace rt_resample;
  if (name == "undistort") {
    CameraModel cam;
    const double s = w / 1920.0;
    cam.K = {1400 * s, 0, 960 * s, 0, 1400 * s, 540.0 * h / 1080.0, 0, 0, 1};
    cam.distortion = {-0.28, 0.09, 0.001, -0.0005, -0.01};
    cam.width = w;
    cam.height = h;
    return sample_map(w, h, undistort_rectify_map(cam));
  }
  if (name == "rotate7") return sample_map(w, h, projective_map(rotation(7.0, 0.5 * (w - 1), 0.5 * (h - 1)), w, h));
  throw std::invalid_argument("unknown map '" + name + "' (undistort, rotate7)");
}

// A deterministic natural-looking test frame: smooth shading, edges and texture in every byte.
inline std::vector<uint8_t> make_frame(rt_resample::engine::PixelFormat f, int w, int h) {
  std::vector<uint8_t> data(rt_resample::engine::packed_frame_bytes(f, w, h));
  uint32_t s = 12345;
  for (std::size_t i = 0; i < data.size(); ++i) {
    s = s * 1664525u + 1013904223u;
    const std::size_t px = i / 3;
    const double x = double(px % std::size_t(w)), y = double(px / std::size_t(w) % std::size_t(h));
    double v = 128 + 60 * std::sin(0.021 * x + 0.3 * double(i % 3)) * std::cos(0.017 * y);
    v += ((int(x) / 40 + int(y) / 30) % 2) ? 30 : -30;
    v += double(s >> 27) - 16;
    data[i] = uint8_t(std::min(255.0, std::max(0.0, v)));
  }
  return data;
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// CPU time of the calling thread: on a shared machine it leaves out the time other processes
// hold the core, so single-thread medians stay comparable between runs (wall time is reported
// too).
inline double thread_cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

struct Timing {
  double wall_ms = 0, cpu_ms = 0;
};

// Median wall and thread-CPU time of fn over `frames` runs after one warm-up run.
template <typename Fn>
Timing time_median(int frames, Fn&& fn) {
  using Clock = std::chrono::steady_clock;
  fn();  // warm-up: caches, page faults, lazily chosen dispatch
  std::vector<double> wall, cpu;
  for (int i = 0; i < frames; ++i) {
    const double c0 = thread_cpu_ms();
    const auto t0 = Clock::now();
    fn();
    wall.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    cpu.push_back(thread_cpu_ms() - c0);
  }
  return {median(wall), median(cpu)};
}

}  // namespace qiwarp_bench
