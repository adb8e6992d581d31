// The real-time engine's entry point: prepare once per (kernel, pixel format, input size, map),
// then process every frame into a caller-owned buffer with no allocation.
//
//   rt_resample::engine::Resampler r(*rt_resample::find_kernel("sacht-quadratic"),
//                                    PixelFormat::kRgb24, 1920, 1080, map);   // map: CoordMap
//   for (;;) r.process(in_frame, out_frame);   // ConstFrameView in, FrameView out (same format)
//
// Per frame: every channel is prefiltered into a padded coefficient plane (float32 or fixed
// point), then the static map's gather-and-weight writes the output. The output frame has the
// map's size, the input's format. Chroma of YUYV/NV12 is warped on its own grid (see
// pixel_format.h and docs/engine.md). Threads: unpack and gather are split into bands of rows, the
// prefilter into channels, over a pool created here; every output value is computed by the same
// arithmetic whatever the thread count, so the output is bit-identical for 1 or N threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "rt_resample/border.h"
#include "rt_resample/coord_map.h"
#include "rt_resample/engine/pixel_format.h"
#include "rt_resample/image.h"
#include "rt_resample/kernel_def.h"

namespace rt_resample {
namespace engine {

enum class Arithmetic {
  kAuto,   // float: the most accurate path and the faster one in every rt-bench case but the
           // RGB24 cubic, where they are level (the fixed-point path takes 0.94-1.68x its time
           // on AVX2); kFixed is the opt-in for integer-only pipelines
  kFloat,  // float32 prefilter and gather
  kFixed,  // int32 prefilter, int16 coefficients, int16 x int16 -> int32 gather (8-bit formats)
};
const char* arithmetic_name(Arithmetic a);  // "auto", "float", "fixed"

struct ResamplerOptions {
  BorderSpec border;                     // fill (kConstant) is in output sample units
  Arithmetic arithmetic = Arithmetic::kAuto;
  int threads = 1;                       // >= 1; the pool is created by the constructor
};

// Wall time of the last process() call's stages, in milliseconds.
struct StageTimes {
  double prefilter_ms = 0;  // unpack + prefilter of every channel
  double gather_ms = 0;     // gather-and-weight + pack of every channel
  // CPU time of the calling thread in the same stages: with threads == 1 the stage cost without
  // the time other processes held the core (what rt-bench reports on a shared machine).
  double prefilter_cpu_ms = 0;
  double gather_cpu_ms = 0;
};

class Resampler {
 public:
  // Throws std::invalid_argument with a message naming the problem (invalid kernel, size not
  // allowed by the format, empty or inconsistent map, fixed point asked for 16-bit or float samples,
  // threads < 1, non-finite map coordinates).
  Resampler(const KernelDef& kernel, PixelFormat format, int in_width, int in_height,
            const CoordMap& map, const ResamplerOptions& options = {});
  ~Resampler();
  Resampler(Resampler&&) noexcept;
  Resampler& operator=(Resampler&&) noexcept;

  // in: in_width() x in_height() of format(); out: out_width() x out_height() of format(). The
  // two must not overlap. Throws std::invalid_argument on a size/format mismatch or null plane.
  void process(const ConstFrameView& in, const FrameView& out);
  // Interleaved 8-bit images: kGray8 (1 channel), kRgb24/kBgr24 (3), kRgba32 (4).
  void process(ImageView<const uint8_t> in, ImageView<uint8_t> out);
  // kGray16.
  void process(ImageView<const uint16_t> in, ImageView<uint16_t> out);
  // kGrayF32 (float path; output unrounded and unclamped).
  void process(ImageView<const float> in, ImageView<float> out);

  PixelFormat format() const;
  Arithmetic arithmetic() const;  // resolved (never kAuto)
  int in_width() const;
  int in_height() const;
  int out_width() const;
  int out_height() const;
  int threads() const;
  const KernelDef& kernel() const;

  std::size_t map_bytes() const;     // the static maps (luma and chroma grids)
  std::size_t buffer_bytes() const;  // coefficient planes, planar copies and scratch
  std::size_t plane_bytes() const;   // the coefficient planes alone (written and read per frame)
  double map_bytes_per_pixel() const;
  const StageTimes& last_times() const;
  // e.g. "sacht-quadratic rgb24 1920x1080->1920x1080 fixed AVX3 1 thread, map 6.0 B/px".
  std::string describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The map of a format's chroma grid as the Resampler builds it from the luma map: YUYV's at half
// width, NV12's and I420's at half width and height with MPEG-2 siting (pixel_format.h); the luma
// map itself for formats without a chroma grid. For callers doing the same work another way
// (rt-bench's OpenCV peers remap the chroma plane with it).
CoordMap chroma_grid_map(PixelFormat format, const CoordMap& luma);

}  // namespace engine
}  // namespace rt_resample
