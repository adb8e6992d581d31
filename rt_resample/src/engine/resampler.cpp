#include "rt_resample/engine/resampler.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>
#include <vector>

#include <hwy/aligned_allocator.h>

#include "rt_resample/convert.h"
#include "rt_resample/engine/stages.h"
#include "rt_resample/engine/static_map.h"
#include "rt_resample/kernels.h"
#include "rt_resample/simd_targets.h"
#include "src/engine/worker_pool.h"

namespace rt_resample {
namespace engine {

const char* arithmetic_name(Arithmetic a) {
  switch (a) {
    case Arithmetic::kAuto: return "auto";
    case Arithmetic::kFloat: return "float";
    case Arithmetic::kFixed: return "fixed";
  }
  return "?";
}

namespace {

// Where one channel's samples are in a frame: plane, byte offset of sample 0, byte step.
struct ChannelPlace {
  int plane;
  int offset;
  int step;
};

template <typename T>
struct AlignedBuffer {
  hwy::AlignedFreeUniquePtr<T[]> data;
  std::size_t size = 0;
  void resize(std::size_t n) {
    data = hwy::AllocateAligned<T>(n);
    if (!data) throw std::bad_alloc();
    std::memset(data.get(), 0, n * sizeof(T));  // padding lanes start defined
    size = n;
  }
  T* get() const { return data.get(); }
};

// One sampling grid (luma, or chroma) and its channels.
struct Grid {
  PlaneLayout layout;
  LinePlan rows, cols;
  StaticMap map;
  FixedFormat q;
  std::vector<ChannelPlace> places;
  // Planar 8-bit copies of interleaved channels (the unpack stage), empty when the frame's
  // channel is already planar.
  bool unpack = false;
  std::vector<AlignedBuffer<uint8_t>> planar;
  int plane_of_channels = 0, step = 1;
  std::vector<int> offsets;
  bool packs = false;  // output channels are exactly the interleaved samples of one plane
  std::vector<AlignedBuffer<float>> planes_f;
  std::vector<AlignedBuffer<int16_t>> planes_q;
};

// The luma map carried to a chroma grid: chroma sample (i, j) sits at luma position
// (sx * i + ox, sy * j + oy) on both the input and the output grids.
CoordMap chroma_map(const CoordMap& luma, int cw, int ch, int sy, double oy) {
  CoordMap m;
  m.width = cw;
  m.height = ch;
  m.x.resize(std::size_t(cw) * ch);
  m.y.resize(m.x.size());
  for (int j = 0; j < ch; ++j) {
    for (int i = 0; i < cw; ++i) {
      // Output luma position (2i, sy*j + oy): oy is 0 or 0.5, between luma rows sy*j and sy*j+1.
      const std::size_t a = std::size_t(sy * j) * luma.width + 2 * i;
      double X = luma.x[a], Y = luma.y[a];
      if (oy != 0) {
        const std::size_t b = a + luma.width;
        X = (1 - oy) * X + oy * luma.x[b];
        Y = (1 - oy) * Y + oy * luma.y[b];
      }
      m.x[std::size_t(j) * cw + i] = X / 2;
      m.y[std::size_t(j) * cw + i] = (Y - oy) / sy;
    }
  }
  return m;
}

using Clock = std::chrono::steady_clock;

// Output columns per gather strip (a multiple of every vector length, so tiles stay aligned).
// Measured: strips of 256 columns made the rotation no faster and RGB 30 % slower (per-call
// overhead), so whole rows it is; the column-range gather stays for callers that tile.
constexpr int kGatherStrip = 1 << 20;

// Rows [first, last) of task `task` of `tasks` over `rows` rows: the bands every stage splits a
// grid into, the same for grids of the same height.
struct Band {
  int first, last;
};
Band band_of(int rows, int task, int tasks) {
  return {int(int64_t(rows) * task / tasks), int(int64_t(rows) * (task + 1) / tasks)};
}
double thread_cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

// Each format's chroma grid through chroma_map (declared in resampler.h).
CoordMap chroma_grid_map(PixelFormat format, const CoordMap& luma) {
  switch (format) {
    case PixelFormat::kYuyv: return chroma_map(luma, luma.width / 2, luma.height, 1, 0.0);
    case PixelFormat::kNv12:
    case PixelFormat::kI420: return chroma_map(luma, luma.width / 2, luma.height / 2, 2, 0.5);
    default: return luma;
  }
}

struct Resampler::Impl {
  const KernelDef* kernel = nullptr;
  PixelFormat format = PixelFormat::kGray8;
  Arithmetic arithmetic = Arithmetic::kFloat;
  ResamplerOptions options;
  int in_w = 0, in_h = 0, out_w = 0, out_h = 0;
  std::vector<Grid> grids;
  GatherKernel gk;
  std::unique_ptr<detail::WorkerPool> pool;
  // Per task: prefilter scratch (+ fixed work plane), gather row buffers.
  struct Scratch {
    AlignedBuffer<float> f;
    AlignedBuffer<int32_t> i;
    AlignedBuffer<float> row_f;
    AlignedBuffer<uint8_t> row_u8;
  };
  std::vector<Scratch> scratch;
  int scratch_lanes = 0;  // the 32-bit lanes the prefilter scratch is sized for
  StageTimes times;
  std::size_t row_capacity = 0;

  // The frame being processed (set by process(), read by the tasks).
  ConstFrameView in;
  FrameView out;

  explicit Impl(const KernelDef& k) : kernel(&k), gk(k) {}

  int channels_total() const {
    int c = 0;
    for (const Grid& g : grids) c += int(g.places.size());
    return c;
  }

  // The grid of channel ch (channels numbered across the grids) and its index there.
  Grid& grid_of(int ch, int& c) {
    int gi = 0;
    c = ch;
    while (c >= int(grids[gi].places.size())) c -= int(grids[gi++].places.size());
    return grids[gi];
  }

  // The prefilter's work items: the pieces of rows of every channel (prefilter_pieces, fixed by
  // the channel's height, never by the thread count, so the planes are the same for any count).
  int prefilter_items() {
    int items = 0, c;
    for (int ch = 0; ch < channels_total(); ++ch) items += prefilter_pieces(grid_of(ch, c).cols);
    return items;
  }

  // Prefilter task t of `tasks` (one per pool thread): items t, t + tasks, ... with scratch t, so
  // no two running tasks share scratch. One channel's pieces go to different tasks: a gray frame
  // splits too.
  void prefilter_task(int task, int tasks) {
    int item = 0, c;
    for (int ch = 0; ch < channels_total(); ++ch) {
      const int pieces = prefilter_pieces(grid_of(ch, c).cols);
      for (int k = 0; k < pieces; ++k, ++item)
        if (item % tasks == task) prefilter_piece(ch, k, scratch[std::size_t(task)]);
    }
  }

  // The padding rows above and below the image, after every piece: channels t, t + tasks, ...
  void finish_task(int task, int tasks) {
    int c;
    for (int ch = task; ch < channels_total(); ch += tasks) {
      Grid& g = grid_of(ch, c);
      if (arithmetic == Arithmetic::kFloat) prefilter_finish_rows(g.planes_f[c].get(), g.layout, g.rows.mode);
      else prefilter_finish_rows(g.planes_q[c].get(), g.layout, g.rows.mode);
    }
  }

  void prefilter_piece(int ch, int piece, Scratch& s) {
    int c;
    Grid& g = grid_of(ch, c);
    const ChannelPlace& pl = g.places[c];
    ChannelSource src;
    src.bytes = sample_bytes(format);
    if (g.unpack) {
      src.base = g.planar[c].get();
      src.row_stride = g.layout.width;
      src.step = 1;
    } else {
      src.base = in.plane[pl.plane] + pl.offset;
      src.row_stride = in.stride[pl.plane];
      src.step = pl.step;
    }
    if (arithmetic == Arithmetic::kFloat) {
      prefilter_piece_f32(src, g.rows, g.cols, g.layout, piece, g.planes_f[c].get(), s.f.get());
    } else {
      prefilter_piece_fixed(src, g.rows, g.cols, g.q, g.layout, piece, s.i.get(), g.planes_q[c].get());
    }
  }

  // Unpack task t: a band of input rows of every grid with interleaved channels.
  void unpack_band(int task, int tasks) {
    for (Grid& g : grids) {
      if (!g.unpack) continue;
      const int H = g.layout.height, W = g.layout.width;
      const auto [j0, j1] = band_of(H, task, tasks);
      const int nc = int(g.places.size());
      uint8_t* dst[8];
      for (int j = j0; j < j1; ++j) {
        for (int c = 0; c < nc; ++c) dst[c] = g.planar[c].get() + std::size_t(j) * W;
        unpack_row(in.plane[g.plane_of_channels] + std::ptrdiff_t(j) * in.stride[g.plane_of_channels], g.step,
                   g.offsets.data(), nc, W, dst);
      }
    }
  }

  void gather_band_f32(int task, int tasks);

  // Gather task t: a band of output rows of every grid.
  void gather_band_yuyv(int task, int tasks);
  void gather_band(int task, int tasks) {
    if (format == PixelFormat::kGrayF32) return gather_band_f32(task, tasks);
    if (format == PixelFormat::kYuyv) return gather_band_yuyv(task, tasks);
    Scratch& s = scratch[std::size_t(task)];
    for (Grid& g : grids) {
      const int H = g.map.height(), W = g.map.width();
      const auto [j0, j1] = band_of(H, task, tasks);
      const int nc = int(g.places.size());
      const float* pf[8];
      const int16_t* pq[8];
      float* rf[8];
      uint8_t* ru[8];
      for (int c = 0; c < nc; ++c) {
        // row_f exists for float arithmetic only (an offset from its null pointer is undefined).
        if (arithmetic == Arithmetic::kFloat) {
          pf[c] = g.planes_f[c].get();
          rf[c] = s.row_f.get() + std::size_t(c) * row_capacity;
        } else {
          pq[c] = g.planes_q[c].get();
          rf[c] = nullptr;
        }
        ru[c] = s.row_u8.get() + std::size_t(c) * row_capacity;
      }
      // Strips of kGatherStrip output columns, all rows of the band in each: an input window then
      // stays in cache from one output row to the next even when a row crosses many input rows.
      for (int x0 = 0; x0 < W; x0 += kGatherStrip) {
        const int x1 = std::min(W, x0 + kGatherStrip), n = x1 - x0;
        for (int j = j0; j < j1; ++j) {
          if (arithmetic == Arithmetic::kFloat) {
            gather_row_f32(pf, nc, g.map, gk, options.border, j, x0, x1, rf);
          } else {
            gather_row_fixed(pq, nc, g.map, gk, g.q, options.border, j, x0, x1, ru);
          }
          for (int c = 0; c < nc; ++c) {
            const ChannelPlace& pl = g.places[c];
            uint8_t* dst = out.plane[pl.plane] + std::ptrdiff_t(j) * out.stride[pl.plane] + pl.offset +
                           std::ptrdiff_t(x0) * pl.step;
            if (sample_bytes(format) == 2) {
              for (int i = 0; i < n; ++i) {
                const float v = std::nearbyint(std::min(std::max(rf[c][x0 + i], 0.0f), 65535.0f));
                const uint16_t u = uint16_t(v);
                std::memcpy(dst + std::ptrdiff_t(i) * pl.step, &u, 2);
              }
              continue;
            }
            if (g.packs) continue;
            if (arithmetic == Arithmetic::kFloat) convert_f32_to_u8(rf[c] + x0, ru[c] + x0, std::size_t(n));
            if (pl.step == 1) {
              std::memcpy(dst, ru[c] + x0, std::size_t(n));
            } else {
              const uint8_t* src = ru[c] + x0;
              for (int i = 0; i < n; ++i) dst[std::ptrdiff_t(i) * pl.step] = src[i];
            }
          }
          if (g.packs) {
            uint8_t* dst = out.plane[g.plane_of_channels] + std::ptrdiff_t(j) * out.stride[g.plane_of_channels] +
                           std::ptrdiff_t(x0) * nc;
            if (arithmetic == Arithmetic::kFloat) {
              const float* seg[8];
              for (int c = 0; c < nc; ++c) seg[c] = rf[c] + x0;
              pack_row_f32(seg, nc, n, dst);  // rounded to 8 bits and interleaved in one pass
            } else {
              const uint8_t* seg[8];
              for (int c = 0; c < nc; ++c) seg[c] = ru[c] + x0;
              pack_row(seg, nc, n, dst);
            }
          }
        }
      }
    }
  }
};

// gather_band for kGrayF32 (one grid, one channel, the float path): the gather's values go to the
// output as they are, no rounding, no clamping. A function of its own so that gather_band's loop
// for the 8/16-bit formats stays exactly as it was tuned.
void Resampler::Impl::gather_band_f32(int task, int tasks) {
  Scratch& s = scratch[std::size_t(task)];
  const Grid& g = grids[0];
  const int H = g.map.height(), W = g.map.width();
  const auto [j0, j1] = band_of(H, task, tasks);
  const float* pf[1] = {g.planes_f[0].get()};
  float* rf[1] = {s.row_f.get()};
  for (int x0 = 0; x0 < W; x0 += kGatherStrip) {
    const int x1 = std::min(W, x0 + kGatherStrip), n = x1 - x0;
    for (int j = j0; j < j1; ++j) {
      gather_row_f32(pf, 1, g.map, gk, options.border, j, x0, x1, rf);
      std::memcpy(out.plane[0] + std::ptrdiff_t(j) * out.stride[0] + std::ptrdiff_t(x0) * 4, rf[0] + x0,
                  std::size_t(n) * 4);
    }
  }
}

// gather_band for kYuyv: its luma grid (Y0, Y1 of each pair) and its chroma grid (U, V) share
// every output row, so row by row both are gathered and the row is written once, interleaved
// (pack_yuyv_row): nothing is read back from the output, which may be uncached device memory
// (a V4L2 or DRM buffer), and the per-byte strided stores of the general loop are avoided (they
// were 14 % of a YUYV frame's profile). Whole rows (kGatherStrip is wider than any frame).
void Resampler::Impl::gather_band_yuyv(int task, int tasks) {
  Scratch& s = scratch[std::size_t(task)];
  const Grid& gy = grids[0];
  const Grid& gc = grids[1];
  const int H = gy.map.height(), W = gy.map.width(), pairs = gc.map.width();
  const auto [j0, j1] = band_of(H, task, tasks);
  for (int j = j0; j < j1; ++j) {
    uint8_t* dst = out.plane[0] + std::ptrdiff_t(j) * out.stride[0];
    if (arithmetic == Arithmetic::kFloat) {
      const float* py[1] = {gy.planes_f[0].get()};
      const float* puv[2] = {gc.planes_f[0].get(), gc.planes_f[1].get()};  // places: U, then V
      float* ry[1] = {s.row_f.get()};
      float* ruv[2] = {s.row_f.get() + row_capacity, s.row_f.get() + 2 * row_capacity};
      gather_row_f32(py, 1, gy.map, gk, options.border, j, 0, W, ry);
      gather_row_f32(puv, 2, gc.map, gk, options.border, j, 0, pairs, ruv);
      pack_yuyv_row_f32(ry[0], ruv[0], ruv[1], pairs, dst);
    } else {
      const int16_t* py[1] = {gy.planes_q[0].get()};
      const int16_t* puv[2] = {gc.planes_q[0].get(), gc.planes_q[1].get()};
      uint8_t* ry[1] = {s.row_u8.get()};
      uint8_t* ruv[2] = {s.row_u8.get() + row_capacity, s.row_u8.get() + 2 * row_capacity};
      gather_row_fixed(py, 1, gy.map, gk, gy.q, options.border, j, 0, W, ry);
      gather_row_fixed(puv, 2, gc.map, gk, gc.q, options.border, j, 0, pairs, ruv);
      pack_yuyv_row(ry[0], ruv[0], ruv[1], pairs, dst);
    }
  }
}

Resampler::Resampler(const KernelDef& kernel, PixelFormat format, int in_width, int in_height,
                     const CoordMap& map, const ResamplerOptions& options) {
  const std::string why = validate_kernel(kernel);
  if (!why.empty()) throw std::invalid_argument("Resampler: " + why);
  if (const char* p = frame_size_problem(format, in_width, in_height); *p)
    throw std::invalid_argument(std::string("Resampler: input ") + p);
  if (const char* p = frame_size_problem(format, map.width, map.height); *p)
    throw std::invalid_argument(std::string("Resampler: output (map) ") + p);
  if (map.x.size() != std::size_t(map.width) * map.height || map.y.size() != map.x.size())
    throw std::invalid_argument("Resampler: the map's x/y sizes do not match its width x height");
  if (options.threads < 1 || options.threads > 256)
    throw std::invalid_argument("Resampler: threads must be 1..256");
  if (kernel.degree > 15 || kernel.support > 16)
    throw std::invalid_argument("Resampler: kernels up to 16 taps and degree 15 are supported");

  impl_ = std::make_unique<Impl>(kernel);
  Impl& m = *impl_;
  m.format = format;
  m.options = options;
  m.in_w = in_width;
  m.in_h = in_height;
  m.out_w = map.width;
  m.out_h = map.height;
  m.arithmetic = options.arithmetic;
  if (m.arithmetic == Arithmetic::kAuto) m.arithmetic = Arithmetic::kFloat;
  if (m.arithmetic == Arithmetic::kFixed && (format == PixelFormat::kGray16 || format == PixelFormat::kGrayF32))
    throw std::invalid_argument(std::string("Resampler: the fixed-point path is for 8-bit formats; ") +
                                pixel_format_name(format) + " uses float");

  // Grids and where their channels live in a frame.
  struct GridSpec {
    int in_w, in_h;
    CoordMap map;
    std::vector<ChannelPlace> places;
  };
  std::vector<GridSpec> specs;
  switch (format) {
    case PixelFormat::kGray8: specs.push_back({in_width, in_height, map, {{0, 0, 1}}}); break;
    case PixelFormat::kGray16: specs.push_back({in_width, in_height, map, {{0, 0, 2}}}); break;
    case PixelFormat::kGrayF32: specs.push_back({in_width, in_height, map, {{0, 0, 4}}}); break;
    case PixelFormat::kRgb24:
    case PixelFormat::kBgr24: specs.push_back({in_width, in_height, map, {{0, 0, 3}, {0, 1, 3}, {0, 2, 3}}}); break;
    case PixelFormat::kRgba32:
      specs.push_back({in_width, in_height, map, {{0, 0, 4}, {0, 1, 4}, {0, 2, 4}, {0, 3, 4}}});
      break;
    case PixelFormat::kYuyv:
      specs.push_back({in_width, in_height, map, {{0, 0, 2}}});
      specs.push_back({in_width / 2, in_height, chroma_grid_map(format, map), {{0, 1, 4}, {0, 3, 4}}});
      break;
    case PixelFormat::kNv12:
      specs.push_back({in_width, in_height, map, {{0, 0, 1}}});
      specs.push_back({in_width / 2, in_height / 2, chroma_grid_map(format, map), {{1, 0, 2}, {1, 1, 2}}});
      break;
    case PixelFormat::kI420:
      // NV12's chroma grid; U and V are two planar channels (no unpack, written row by row).
      specs.push_back({in_width, in_height, map, {{0, 0, 1}}});
      specs.push_back({in_width / 2, in_height / 2, chroma_grid_map(format, map), {{1, 0, 1}, {2, 0, 1}}});
      break;
  }
  // Scratch for the vector width of the target dispatch selects now (the CPU's widest unless a
  // narrower one is forced); process() refuses a wider target later instead of overrunning it.
  m.scratch_lanes = vector_lanes32();
  std::size_t max_scratch = 0;
  for (GridSpec& s : specs) {
    Grid g;
    g.layout = plane_layout_for(s.in_w, s.in_h, kernel.support, &s.map);
    g.rows = LinePlan(kernel, s.in_w, options.border.mode);
    g.cols = LinePlan(kernel, s.in_h, options.border.mode);
    g.map = StaticMap(s.map, kernel.support, g.layout, options.border);
    g.map.plan_tiles(vector_lanes32());
    g.places = s.places;
    g.plane_of_channels = s.places[0].plane;
    g.step = s.places[0].step;
    for (const ChannelPlace& p : s.places) g.offsets.push_back(p.offset);
    g.unpack = g.step != sample_bytes(format);
    g.packs = sample_bytes(format) == 1 && int(g.places.size()) == g.step;
    for (std::size_t c = 0; g.unpack && c < g.places.size(); ++c) {
      g.planar.emplace_back();
      g.planar.back().resize(std::size_t(g.layout.width) * g.layout.height);
    }
    if (m.arithmetic == Arithmetic::kFixed) g.q = fixed_format_for(g.rows, g.cols, m.gk.scale_bits);
    for (std::size_t c = 0; c < g.places.size(); ++c) {
      if (m.arithmetic == Arithmetic::kFloat) {
        g.planes_f.emplace_back();
        g.planes_f.back().resize(g.layout.elements());
      } else {
        g.planes_q.emplace_back();
        g.planes_q.back().resize(g.layout.elements());
      }
    }
    max_scratch = std::max(max_scratch, prefilter_scratch_elements(g.layout, g.cols, m.scratch_lanes));
    m.row_capacity = std::max(m.row_capacity, std::size_t(g.map.width()) + 64);
    m.grids.push_back(std::move(g));
  }
  // gather_band_yuyv gathers YUYV's luma and chroma grids row by row into the same output rows:
  // chroma_grid_map gives the chroma grid the luma grid's height and half its width.
  if (format == PixelFormat::kYuyv &&
      (m.grids[1].map.height() != m.grids[0].map.height() || 2 * m.grids[1].map.width() != m.grids[0].map.width()))
    throw std::logic_error("Resampler: YUYV's chroma grid must have the luma grid's height and half its width");
  m.pool = std::make_unique<detail::WorkerPool>(options.threads);
  m.scratch.resize(std::size_t(options.threads));
  for (Impl::Scratch& s : m.scratch) {
    if (m.arithmetic == Arithmetic::kFloat) {
      s.f.resize(max_scratch);
      s.row_f.resize(m.row_capacity * 4);
    } else {
      s.i.resize(max_scratch);
    }
    s.row_u8.resize(m.row_capacity * 4);
  }
}

Resampler::~Resampler() = default;
Resampler::Resampler(Resampler&&) noexcept = default;
Resampler& Resampler::operator=(Resampler&&) noexcept = default;

void Resampler::process(const ConstFrameView& in, const FrameView& out) {
  Impl& m = *impl_;
  if (vector_lanes32() > m.scratch_lanes)
    throw std::logic_error("Resampler::process: the SIMD target has " + std::to_string(vector_lanes32()) +
                           " lanes, the Resampler was prepared for " + std::to_string(m.scratch_lanes) +
                           " (a wider target was forced after construction): construct it again");
  if (in.format != m.format || out.format != m.format)
    throw std::invalid_argument(std::string("Resampler::process: frames must be ") + pixel_format_name(m.format));
  if (in.width != m.in_w || in.height != m.in_h)
    throw std::invalid_argument("Resampler::process: input frame is " + std::to_string(in.width) + "x" +
                                std::to_string(in.height) + ", prepared for " + std::to_string(m.in_w) +
                                "x" + std::to_string(m.in_h));
  if (out.width != m.out_w || out.height != m.out_h)
    throw std::invalid_argument("Resampler::process: output frame is " + std::to_string(out.width) + "x" +
                                std::to_string(out.height) + ", the map gives " + std::to_string(m.out_w) +
                                "x" + std::to_string(m.out_h));
  const int planes = plane_count(m.format);
  for (int p = 0; p < planes; ++p) {
    if (!in.plane[p] || !out.plane[p]) throw std::invalid_argument("Resampler::process: null plane");
  }
  if (m.format == PixelFormat::kGrayF32 &&
      ((reinterpret_cast<uintptr_t>(in.plane[0]) | reinterpret_cast<uintptr_t>(out.plane[0]) |
        uintptr_t(in.stride[0]) | uintptr_t(out.stride[0])) % 4) != 0)
    throw std::invalid_argument("Resampler::process: grayf32 rows must be 4-byte aligned");
  m.in = in;
  m.out = out;
  const auto t0 = Clock::now();
  const double c0 = thread_cpu_ms();
  const int channels = m.channels_total();
  struct BandCtx {
    Impl* impl;
    int tasks;
  } ctx{&m, m.pool->threads()};
  m.pool->run(ctx.tasks, [](void* c, int t) {
    auto* b = static_cast<BandCtx*>(c);
    b->impl->unpack_band(t, b->tasks);
  }, &ctx);
  BandCtx pieces{&m, std::min(m.prefilter_items(), ctx.tasks)};
  m.pool->run(pieces.tasks, [](void* c, int t) {
    auto* b = static_cast<BandCtx*>(c);
    b->impl->prefilter_task(t, b->tasks);
  }, &pieces);
  BandCtx finish{&m, std::min(channels, ctx.tasks)};
  m.pool->run(finish.tasks, [](void* c, int t) {
    auto* b = static_cast<BandCtx*>(c);
    b->impl->finish_task(t, b->tasks);
  }, &finish);
  const auto t1 = Clock::now();
  m.times.prefilter_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  const double c1 = thread_cpu_ms();
  m.times.prefilter_cpu_ms = c1 - c0;
  m.pool->run(ctx.tasks, [](void* c, int t) {
    auto* b = static_cast<BandCtx*>(c);
    b->impl->gather_band(t, b->tasks);
  }, &ctx);
  m.times.gather_ms = ms_since(t1);
  m.times.gather_cpu_ms = thread_cpu_ms() - c1;
}

namespace {
int format_channels(PixelFormat f) {
  switch (f) {
    case PixelFormat::kGray8:
    case PixelFormat::kGray16:
    case PixelFormat::kGrayF32: return 1;
    case PixelFormat::kRgb24:
    case PixelFormat::kBgr24: return 3;
    case PixelFormat::kRgba32: return 4;
    default: return 0;
  }
}

template <typename T, typename U>
void check_view(const ImageView<T>& v, PixelFormat f, const char* which) {
  const int c = format_channels(f);
  if (c == 0) throw std::invalid_argument(std::string("Resampler::process: ") + pixel_format_name(f) +
                                          " frames need the FrameView overload");
  if (v.channels != c || v.pixel_stride != c || v.channel_stride != 1)
    throw std::invalid_argument(std::string("Resampler::process: the ") + which + " image must be interleaved with " +
                                std::to_string(c) + " channel(s) for " + pixel_format_name(f));
  (void)sizeof(U);
}
}  // namespace

void Resampler::process(ImageView<const uint8_t> in, ImageView<uint8_t> out) {
  if (sample_bytes(impl_->format) != 1)
    throw std::invalid_argument(std::string("Resampler::process: ") + pixel_format_name(impl_->format) +
                                " needs " + (impl_->format == PixelFormat::kGray16 ? "uint16" : "float") + " images");
  check_view<const uint8_t, uint8_t>(in, impl_->format, "input");
  check_view<uint8_t, uint8_t>(out, impl_->format, "output");
  ConstFrameView fi;
  fi.format = impl_->format;
  fi.width = in.width;
  fi.height = in.height;
  fi.plane[0] = in.data;
  fi.stride[0] = in.row_stride;
  FrameView fo;
  fo.format = impl_->format;
  fo.width = out.width;
  fo.height = out.height;
  fo.plane[0] = out.data;
  fo.stride[0] = out.row_stride;
  process(fi, fo);
}

void Resampler::process(ImageView<const uint16_t> in, ImageView<uint16_t> out) {
  if (impl_->format != PixelFormat::kGray16)
    throw std::invalid_argument("Resampler::process: uint16 images are for gray16");
  check_view<const uint16_t, uint16_t>(in, impl_->format, "input");
  check_view<uint16_t, uint16_t>(out, impl_->format, "output");
  ConstFrameView fi;
  fi.format = impl_->format;
  fi.width = in.width;
  fi.height = in.height;
  fi.plane[0] = reinterpret_cast<const uint8_t*>(in.data);
  fi.stride[0] = in.row_stride * 2;
  FrameView fo;
  fo.format = impl_->format;
  fo.width = out.width;
  fo.height = out.height;
  fo.plane[0] = reinterpret_cast<uint8_t*>(out.data);
  fo.stride[0] = out.row_stride * 2;
  process(fi, fo);
}

void Resampler::process(ImageView<const float> in, ImageView<float> out) {
  if (impl_->format != PixelFormat::kGrayF32)
    throw std::invalid_argument("Resampler::process: float images are for grayf32");
  check_view<const float, float>(in, impl_->format, "input");
  check_view<float, float>(out, impl_->format, "output");
  ConstFrameView fi;
  fi.format = impl_->format;
  fi.width = in.width;
  fi.height = in.height;
  fi.plane[0] = reinterpret_cast<const uint8_t*>(in.data);
  fi.stride[0] = in.row_stride * 4;
  FrameView fo;
  fo.format = impl_->format;
  fo.width = out.width;
  fo.height = out.height;
  fo.plane[0] = reinterpret_cast<uint8_t*>(out.data);
  fo.stride[0] = out.row_stride * 4;
  process(fi, fo);
}

PixelFormat Resampler::format() const { return impl_->format; }
Arithmetic Resampler::arithmetic() const { return impl_->arithmetic; }
int Resampler::in_width() const { return impl_->in_w; }
int Resampler::in_height() const { return impl_->in_h; }
int Resampler::out_width() const { return impl_->out_w; }
int Resampler::out_height() const { return impl_->out_h; }
int Resampler::threads() const { return impl_->pool->threads(); }

const KernelDef& Resampler::kernel() const { return *impl_->kernel; }
const StageTimes& Resampler::last_times() const { return impl_->times; }

std::size_t Resampler::map_bytes() const {
  std::size_t b = 0;
  for (const Grid& g : impl_->grids) b += g.map.bytes();
  return b;
}

double Resampler::map_bytes_per_pixel() const {
  return double(map_bytes()) / (double(impl_->out_w) * impl_->out_h);
}

std::size_t Resampler::buffer_bytes() const {
  std::size_t b = 0;
  for (const Grid& g : impl_->grids) {
    for (const auto& p : g.planes_f) b += p.size * sizeof(float);
    for (const auto& p : g.planes_q) b += p.size * sizeof(int16_t);
    for (const auto& p : g.planar) b += p.size;
  }
  for (const auto& s : impl_->scratch)
    b += s.f.size * 4 + s.i.size * 4 + s.row_f.size * 4 + s.row_u8.size;
  return b;
}

std::size_t Resampler::plane_bytes() const {
  std::size_t b = 0;
  for (const Grid& g : impl_->grids) {
    for (const auto& p : g.planes_f) b += p.size * sizeof(float);
    for (const auto& p : g.planes_q) b += p.size * sizeof(int16_t);
  }
  return b;
}

std::string Resampler::describe() const {
  const Impl& m = *impl_;
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s %s %dx%d->%dx%d %s %s %d thread%s, map %.2f B/px, %.0f%% tiles",
                m.kernel->name, pixel_format_name(m.format), m.in_w, m.in_h, m.out_w, m.out_h,
                arithmetic_name(m.arithmetic), active_simd_target().c_str(), threads(), threads() == 1 ? "" : "s",
                map_bytes_per_pixel(), 100.0 * m.grids[0].map.tile_fraction());
  return buf;
}

}  // namespace engine
}  // namespace rt_resample
