// The real-time engine (rt_resample/engine) against the double reference (reference::prefilter +
// reference::resample, evaluated at the static map's quantized positions), on whichever Highway
// target the suite was started with (QIWARP_SIMD_TARGET): float within 1e-4 relative, fixed point
// within 1 LSB, SIMD kernels against their scalar definitions (fixed point bit for bit), every
// pixel format, borders, threads, no allocation per frame, and the cost of the 1/256-pixel phase
// quantization in PSNR.
// This file replaces the global operator new/delete (malloc/free) to count allocations; GCC's
// pairing check cannot see that they match.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "../reference/test_kernels.h"
#include "rt_resample/convert.h"
#include "rt_resample/engine/resampler.h"
#include "rt_resample/engine/stages.h"
#include "rt_resample/kernels.h"
#include "rt_resample/reference.h"
#include "rt_resample/simd_targets.h"
#include "rt_resample/warps.h"

// Counts heap allocations while armed (the "no allocation per frame" check).
static std::atomic<bool> g_count_allocations{false};
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  if (g_count_allocations) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace rt_resample;
using namespace rt_resample::engine;
namespace rr = rt_resample::reference;
namespace er = rt_resample::engine::reference;

const KernelDef& kernel(const char* name) {
  const KernelDef* k = find_kernel(name);
  REQUIRE_MESSAGE(k != nullptr, "generated kernel missing: " << name);
  return *k;
}

// A test image with smooth gradients, fine texture and sharp edges, values in [0, peak].
std::vector<double> test_image(int w, int h, int channels, double peak, unsigned seed) {
  std::vector<double> img(std::size_t(w) * h * channels);
  uint32_t s = seed * 2654435761u + 1;
  auto rnd = [&] {
    s = s * 1664525u + 1013904223u;
    return double(s >> 8) / double(1u << 24);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        double v = 0.5 + 0.25 * std::sin(0.13 * x + 0.7 * c) * std::cos(0.09 * y - 0.3 * c);
        v += ((x / 7 + y / 5 + c) % 2 ? 0.15 : -0.15);  // edges
        v += 0.1 * (rnd() - 0.5);                        // texture
        img[(std::size_t(y) * w + x) * channels + c] = std::round(std::min(1.0, std::max(0.0, v)) * peak);
      }
  return img;
}

// A rotation + scale + shift map reaching a few pixels beyond the input on every side (so the
// exception path and every border rule are exercised), or far outside for some pixels.
CoordMap warp_map(int out_w, int out_h, int in_w, int in_h, double degrees, double scale) {
  const double c = std::cos(degrees * M_PI / 180) / scale, s = std::sin(degrees * M_PI / 180) / scale;
  CoordMap m;
  m.width = out_w;
  m.height = out_h;
  for (int j = 0; j < out_h; ++j)
    for (int i = 0; i < out_w; ++i) {
      const double u = i - 0.5 * (out_w - 1), v = j - 0.5 * (out_h - 1);
      m.x.push_back(c * u - s * v + 0.5 * (in_w - 1) + 0.37);
      m.y.push_back(s * u + c * v + 0.5 * (in_h - 1) - 0.21);
    }
  return m;
}

// reference::prefilter then reference::resample of channel-interleaved doubles at `map`.
std::vector<double> reference_output(const std::vector<double>& img, int w, int h, int channels,
                                     const KernelDef& k, const CoordMap& map, BorderSpec border) {
  std::vector<double> c = img;
  rr::prefilter(interleaved_view(c.data(), w, h, channels), k, border);
  std::vector<double> out(std::size_t(map.width) * map.height * channels);
  rr::resample(interleaved_view<const double>(c.data(), w, h, channels), map, k, border,
                      interleaved_view(out.data(), map.width, map.height, channels));
  return out;
}

std::vector<uint8_t> to_u8(const std::vector<double>& v) {
  std::vector<uint8_t> o(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) o[i] = uint8_t(v[i]);
  return o;
}

// The prefilter and gather suites' kernels: baselines (W = 4, 5, 6; without IFIR: keys) and every
// sacht-* kernel of the generated table (W = 2..6), so the kernels qi-design adds are tested as
// soon as the header has them (~0.04 s per kernel and target, mostly the gather case).
const std::vector<const char*>& engine_kernels() {
  static const std::vector<const char*> names = [] {
    std::vector<const char*> v = {"bspline3", "keys", "bspline4", "bspline5", "omoms3"};
    for (const KernelDef& k : all_kernels())
      if (k.name && std::string_view(k.name).substr(0, 6) == "sacht-") v.push_back(k.name);
    return v;
  }();
  return names;
}
// The largest gain of the 1-D prefilter q = FIR / IFIR over frequency, from the taps' DTFTs on
// a 1/1024 grid (independent of LinePlan's operator norms, which bound it from above).
double prefilter_peak_gain(const KernelDef& k) {
  auto dtft = [](const double* t, int n, double w) {
    double v = 0;
    for (int i = 0; i < n; ++i) v += t[i] * std::cos(2 * M_PI * w * (i - n / 2));
    return v;
  };
  double g = 0;
  for (int i = 0; i <= 512; ++i) {
    const double w = i / 1024.0;
    const double e = k.ifir_taps > 0 ? dtft(k.ifir, k.ifir_taps, w) : 1.0;
    g = std::max(g, std::fabs(dtft(k.fir, k.fir_taps, w) / e));
  }
  return g;
}

// Whether the int16 path takes the kernel. It refuses when a 2-D prefiltered coefficient,
// 255 (1 + g_rows g_cols) / 2 at most, cannot fit int16 (line_plan.cpp: fixed_format_for),
// which a 1-D peak gain above 16 guarantees (g >= peak); such kernels (the quartic's IFIR has a
// gain of ~31 at Nyquist, the quintic's ~150) must be refused with the message, not
// mis-computed (line_plan.cpp refuses a coefficient >= 4 or a missing headroom, both "(use the
// float path)"). Every other kernel must be accepted.
bool fixed_point_accepted(const KernelDef& k, const LinePlan& rows, const LinePlan& cols, int scale_bits) {
  const double peak = prefilter_peak_gain(k);
  CAPTURE(peak);
  if (peak > 16) {
    CHECK_THROWS_WITH(fixed_format_for(rows, cols, scale_bits), doctest::Contains("(use the float path)"));
    return false;
  }
  CHECK_NOTHROW(fixed_format_for(rows, cols, scale_bits));
  return true;
}
const Border kBorders[] = {Border::kHalfSymmetric, Border::kWholeSymmetric, Border::kClamp,
                           Border::kConstant};

}  // namespace

TEST_CASE("LinePlan solves the IFIR system exactly for every border rule and short lines") {
  for (const char* name : {"sacht-published-quadratic", "bspline3", "bspline5"}) {
    const KernelDef& k = kernel(name);
    for (Border b : kBorders) {
      for (int n : {1, 2, 3, 5, 17, 300}) {
        CAPTURE(std::string(name));
        CAPTURE(n);
        const LinePlan p(k, n, b);
        // Solve with the plan in double, then apply e with the extension: must give g back.
        std::vector<double> g(n), c(n);
        for (int i = 0; i < n; ++i) g[i] = std::sin(1.7 * i) * 100 + 50;
        c = g;
        for (int i = 0; i < n; ++i)
          for (int l = 1; l <= p.m && l <= i; ++l) c[i] -= p.lower[i * p.m + l - 1] * c[i - l];
        for (int i = n - 1; i >= 0; --i) {
          double s = p.inv_diag[i] * c[i];
          for (int l = 1; l <= p.m && i + l < n; ++l) s -= p.upper[i * p.m + l - 1] * c[i + l];
          c[i] = s;
        }
        const Border mode = b == Border::kConstant ? Border::kHalfSymmetric : b;
        const int m = k.ifir_taps / 2;
        for (int i = 0; i < n; ++i) {
          double s = 0;
          for (int j = -m; j <= m; ++j) s += k.ifir[m + j] * c[extend_index(i + j, n, mode)];
          REQUIRE(s == doctest::Approx(g[i]).epsilon(1e-12));
        }
        if (n == 300 && k.ifir_causal) {
          // The middle rows are the kernel's steady state (thesis §3.6).
          CHECK(p.lower[150 * p.m] == doctest::Approx(k.ifir_causal[0]).epsilon(1e-12));
          CHECK(1.0 / p.inv_diag[150] == doctest::Approx(k.ifir_gain).epsilon(1e-12));
        }
      }
    }
  }
}

TEST_CASE("LinePlan gains, measured on a short probe, equal the whole line's operator norm") {
  // The fixed-point headroom comes from forward_gain and line_gain (max row sum of |M| of the FIR +
  // forward part, and of the whole plan). LinePlan measures them on a probe a few settling lengths
  // long; here they are measured on the whole line, column by column.
  for (const char* name : {"sacht-quadratic", "sacht-cubic", "sacht-published-quadratic", "bspline5", "omoms3"}) {
    const KernelDef& k = kernel(name);
    for (Border b : {Border::kHalfSymmetric, Border::kWholeSymmetric, Border::kClamp}) {
      for (int n : {90, 700, 1500, 1920}) {
        CAPTURE(std::string(name));
        CAPTURE(int(b));
        CAPTURE(n);
        const LinePlan p(k, n, b);
        const int r = int(p.fir.size()) / 2;
        std::vector<double> fwd_rows(n, 0.0), all_rows(n, 0.0), col(n), t(n);
        for (int j = 0; j < n; ++j) {
          std::fill(col.begin(), col.end(), 0.0);
          col[j] = 1.0;
          if (!p.fir.empty()) {
            t = col;
            for (int i = 0; i < n; ++i) {
              double s = 0;
              for (int q = -r; q <= r; ++q) s += p.fir[r + q] * t[extend_index(i + q, n, p.mode)];
              col[i] = s;
            }
          }
          for (int i = 0; i < n; ++i)
            for (int l = 1; l <= p.m && l <= i; ++l) col[i] -= p.lower[std::size_t(i) * p.m + l - 1] * col[i - l];
          for (int i = 0; i < n; ++i) fwd_rows[i] += std::fabs(col[i]);
          for (int i = n - 1; i >= 0; --i) {
            double s = p.inv_diag[i] * col[i];
            for (int l = 1; l <= p.m && i + l < n; ++l) s -= p.upper[std::size_t(i) * p.m + l - 1] * col[i + l];
            col[i] = s;
          }
          for (int i = 0; i < n; ++i) all_rows[i] += std::fabs(col[i]);
        }
        double fir_gain = 0;
        for (double v : p.fir) fir_gain += std::fabs(v);
        const double forward = std::max(*std::max_element(fwd_rows.begin(), fwd_rows.end()), fir_gain);
        CHECK(p.forward_gain == doctest::Approx(forward).epsilon(1e-9));
        CHECK(p.line_gain == doctest::Approx(*std::max_element(all_rows.begin(), all_rows.end())).epsilon(1e-9));
      }
    }
  }
}

TEST_CASE("float prefilter: SIMD equals its scalar definition and the double reference") {
  const int w = 53, h = 37;
  const auto img = test_image(w, h, 1, 255, 3);
  const auto bytes = to_u8(img);
  for (const char* name : engine_kernels()) {
    const KernelDef& k = kernel(name);
    for (Border b : kBorders) {
      CAPTURE(std::string(name));
      CAPTURE(int(b));
      const PlaneLayout L = plane_layout_for(w, h, k.support);
      const LinePlan rows(k, w, b), cols(k, h, b);
      std::vector<float> simd(L.elements()), ref(L.elements()), scratch(prefilter_scratch_elements(L, cols));
      const ChannelSource src{bytes.data(), w, 1, 1};
      prefilter_f32(src, rows, cols, L, simd.data(), scratch.data());
      er::prefilter_f32(src, rows, cols, L, ref.data(), scratch.data());
      std::vector<double> exact = img;
      rr::prefilter(interleaved_view(exact.data(), w, h, 1), k, {b, 0.0});
      double peak = 0;
      for (double v : exact) peak = std::max(peak, std::fabs(v));
      for (int y = -L.pad; y < h + L.pad; ++y)
        for (int x = -L.pad; x < w + L.pad; ++x) {
          const Border mode = b == Border::kConstant ? Border::kHalfSymmetric : b;
          const double want = exact[extend_index(y, h, mode) * w + extend_index(x, w, mode)];
          REQUIRE(std::fabs(simd[L.index(x, y)] - want) <= 1e-5 * peak);
          REQUIRE(std::fabs(ref[L.index(x, y)] - want) <= 1e-5 * peak);
        }
    }
  }
}

// The planes agree on every sample of the padded image (not the alignment slack after it).
template <typename T>
bool same_padded_plane(const std::vector<T>& a, const std::vector<T>& b, const PlaneLayout& L) {
  for (int y = -L.pad; y < L.height + L.pad; ++y)
    for (int x = -L.pad; x < L.width + L.pad; ++x)
      if (std::memcmp(&a[L.index(x, y)], &b[L.index(x, y)], sizeof(T)) != 0) return false;
  return true;
}

TEST_CASE("prefilter in pieces of rows: any order of pieces gives the whole call's plane, float near the exact solve, fixed equal to its definition") {
  // 1100 and 1600 rows: two and three pieces (prefilter_pieces); the forward recursion of a
  // piece starts lead_rows above it from zero, so the pieces must meet the exact solve there too.
  const int w = 24;
  for (int h : {1100, 1600}) {
    const auto img = test_image(w, h, 1, 255, 7);
    const auto bytes = to_u8(img);
    for (const char* name : {"sacht-linear", "sacht-quadratic", "sacht-cubic", "bspline3", "omoms5"}) {
      const KernelDef& k = kernel(name);
      for (Border b : {Border::kHalfSymmetric, Border::kClamp}) {
        CAPTURE(std::string(name));
        CAPTURE(h);
        const PlaneLayout L = plane_layout_for(w, h, k.support);
        const LinePlan rows(k, w, b), cols(k, h, b);
        const int pieces = prefilter_pieces(cols);
        REQUIRE(pieces == h / 512);
        CHECK(cols.lead_rows > 5);
        CHECK(cols.lead_rows < 80);
        CHECK(prefilter_piece_row(cols, 0) == 0);
        CHECK(prefilter_piece_row(cols, pieces) == h);
        const ChannelSource src{bytes.data(), w, 1, 1};
        std::vector<float> whole(L.elements()), parts(L.elements(), -1.0f);
        std::vector<float> scratch(prefilter_scratch_elements(L, cols));
        prefilter_f32(src, rows, cols, L, whole.data(), scratch.data());
        for (int piece = pieces - 1; piece >= 0; --piece)  // reversed: no piece relies on another
          prefilter_piece_f32(src, rows, cols, L, piece, parts.data(), scratch.data());
        prefilter_finish_rows(parts.data(), L, b);
        REQUIRE(same_padded_plane(parts, whole, L));
        std::vector<double> exact = img;
        rr::prefilter(interleaved_view(exact.data(), w, h, 1), k, {b, 0.0});
        double peak = 0, worst = 0;
        for (double v : exact) peak = std::max(peak, std::fabs(v));
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) worst = std::max(worst, std::fabs(whole[L.index(x, y)] - exact[y * w + x]));
        CHECK(worst <= 1e-5 * peak);
        if (!fixed_point_accepted(k, rows, cols, 14)) continue;
        const FixedFormat q = fixed_format_for(rows, cols, 14);
        std::vector<int16_t> simd(L.elements()), ref(L.elements()), qparts(L.elements(), int16_t(-1));
        std::vector<int32_t> iscratch(prefilter_scratch_elements(L, cols));
        prefilter_fixed(src, rows, cols, q, L, iscratch.data(), simd.data());
        er::prefilter_fixed(src, rows, cols, q, L, iscratch.data(), ref.data());
        REQUIRE(simd == ref);
        for (int piece = pieces - 1; piece >= 0; --piece)
          prefilter_piece_fixed(src, rows, cols, q, L, piece, iscratch.data(), qparts.data());
        prefilter_finish_rows(qparts.data(), L, b);
        REQUIRE(same_padded_plane(qparts, simd, L));
        double qworst = 0;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x)
            qworst = std::max(qworst, std::fabs(simd[L.index(x, y)] / double(1 << q.coeff_bits) - exact[y * w + x]));
        // As in the fixed-point test below, with 0.04 for the recursions: omoms5 (coeff_bits 1)
        // reaches 0.034 on these taller images, in rows far from the pieces' starts (measured;
        // 0.03 held on that test's 53 x 37 image).
        CHECK(qworst <= 0.5 / (1 << q.coeff_bits) + 0.04);
      }
    }
  }
  const KernelDef& k = kernel("sacht-cubic");
  const LinePlan cols(k, 1080, Border::kHalfSymmetric);
  CHECK(prefilter_pieces(cols) == 2);
  CHECK(prefilter_piece_row(cols, 1) == 540);
  CHECK(prefilter_pieces(LinePlan(k, 1023, Border::kHalfSymmetric)) == 1);
  CHECK_THROWS_AS(prefilter_piece_row(cols, 3), std::invalid_argument);
}

TEST_CASE("fixed-point prefilter: SIMD equals its scalar definition bit for bit, near the reference") {
  const int w = 61, h = 29;
  const auto img = test_image(w, h, 1, 255, 5);
  const auto bytes = to_u8(img);
  for (const char* name : engine_kernels()) {
    const KernelDef& k = kernel(name);
    for (Border b : {Border::kHalfSymmetric, Border::kClamp}) {
      CAPTURE(std::string(name));
      const PlaneLayout L = plane_layout_for(w, h, k.support);
      const LinePlan rows(k, w, b), cols(k, h, b);
      if (!fixed_point_accepted(k, rows, cols, 14)) continue;
      const FixedFormat q = fixed_format_for(rows, cols, 14);
      CHECK(q.coeff_bound * (1 << q.coeff_bits) <= 32767);
      std::vector<int16_t> simd(L.elements()), ref(L.elements());
      std::vector<int32_t> scratch(prefilter_scratch_elements(L, cols));
      const ChannelSource src{bytes.data(), w, 1, 1};
      prefilter_fixed(src, rows, cols, q, L, scratch.data(), simd.data());
      er::prefilter_fixed(src, rows, cols, q, L, scratch.data(), ref.data());
      REQUIRE(simd == ref);
      std::vector<double> exact = img;
      rr::prefilter(interleaved_view(exact.data(), w, h, 1), k, {b, 0.0});
      double worst = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          worst = std::max(worst, std::fabs(simd[L.index(x, y)] / double(1 << q.coeff_bits) - exact[y * w + x]));
      CAPTURE(q.coeff_bits);
      CAPTURE(q.work_bits);
      // int16 rounding, plus the int32 recursions (Q15 coefficients: ~2^-16 relative per product);
      // a FIR part adds its own products ahead of the IFIR, which amplifies their rounding by its
      // gain: 0.005 per extra tap (sacht-cubic-stable, width-5 FIR, line gain 7.9: 0.043).
      CHECK(worst <= 0.5 / (1 << q.coeff_bits) + 0.03 + 0.005 * (k.fir_taps - 1));
    }
  }
}

// The float and (when the kernel's gains allow it) fixed-point coefficient planes of both
// channels of a two-channel interleaved 8-bit image, with the gather's kernel and Q format.
struct TwoChannelPlanes {
  GatherKernel gk;
  bool fixed = false;
  FixedFormat q;
  std::vector<float> pf[2];
  std::vector<int16_t> pq[2];
  const float* planes_f[2];  // pf[c].data(), pq[c].data(): what the gathers take
  const int16_t* planes_q[2];
  TwoChannelPlanes(const TwoChannelPlanes&) = delete;  // planes_f/q point into this object
  TwoChannelPlanes& operator=(const TwoChannelPlanes&) = delete;
  TwoChannelPlanes(const std::vector<uint8_t>& bytes, int w, int h, const KernelDef& k, Border b, const PlaneLayout& L)
      : gk(k) {
    const LinePlan rows(k, w, b), cols(k, h, b);
    fixed = fixed_point_accepted(k, rows, cols, gk.scale_bits);
    if (fixed) q = fixed_format_for(rows, cols, gk.scale_bits);
    std::vector<float> scratch(prefilter_scratch_elements(L, cols));
    std::vector<int32_t> iscratch(prefilter_scratch_elements(L, cols));
    for (int c = 0; c < 2; ++c) {
      pf[c].resize(L.elements());
      pq[c].resize(L.elements());
      const ChannelSource src{bytes.data() + c, 2 * w, 2, 1};
      prefilter_f32(src, rows, cols, L, pf[c].data(), scratch.data());
      if (fixed) prefilter_fixed(src, rows, cols, q, L, iscratch.data(), pq[c].data());
      planes_f[c] = pf[c].data();
      planes_q[c] = pq[c].data();
    }
  }
};

// One output row of both channels, float and 8-bit, with the pointer arrays the gathers take.
struct TwoChannelRows {
  std::vector<float> f[2];
  std::vector<uint8_t> q[2];
  float* pf[2];
  uint8_t* pq[2];
  explicit TwoChannelRows(int n) {
    for (int c = 0; c < 2; ++c) {
      f[c].resize(std::size_t(n));
      q[c].resize(std::size_t(n));
      pf[c] = f[c].data();
      pq[c] = q[c].data();
    }
  }
};

TEST_CASE("gather: float within 1e-4 and fixed point within 1 LSB of the double reference") {
  const int w = 47, h = 41, ow = 45, oh = 43;
  const auto img = test_image(w, h, 2, 255, 9);
  std::vector<uint8_t> bytes = to_u8(img);
  for (const char* name : engine_kernels()) {
    const KernelDef& k = kernel(name);
    for (Border b : kBorders) {
      for (double deg : {0.0, 7.0, 33.0}) {
        CAPTURE(std::string(name));
        CAPTURE(int(b));
        CAPTURE(deg);
        const BorderSpec border{b, 17.0};
        const PlaneLayout L = plane_layout_for(w, h, k.support);
        CoordMap raw = warp_map(ow, oh, w, h, deg, deg == 33.0 ? 0.8 : 1.03);
        raw.x[5] = kOutsideCoordinate;  // far outside: border rule / fill
        StaticMap untiled(raw, k.support, L, border);
        StaticMap tiled = untiled;
        tiled.plan_tiles(vector_lanes32());
        // A tile's two vectors hold a chunk's spread (~N - 1 columns at this scale) plus W - 1
        // taps when W <= N + 1: W = 5 on 4 lanes, W = 5, 6 on 8 (W = 6 on 4 lanes: gathers).
        const int lanes = vector_lanes32();
        if (deg == 7.0 && lanes >= 4 && k.support <= lanes + 1) CHECK(tiled.tile_fraction() > 0.5);
        for (const StaticMap* mp : {&untiled, &tiled}) {
        const StaticMap& map = *mp;
        CHECK(map.bytes_per_pixel() <= 8.0);
        const CoordMap qmap = map.quantized_positions();
        const auto want = reference_output(img, w, h, 2, k, qmap, border);
        const TwoChannelPlanes tp(bytes, w, h, k, b, L);
        TwoChannelRows simd(ow), scalar(ow);
        double worst_f = 0;
        int worst_q = 0;
        for (int j = 0; j < oh; ++j) {
          gather_row_f32(tp.planes_f, 2, map, tp.gk, border, j, simd.pf);
          er::gather_row_f32(tp.planes_f, 2, map, tp.gk, border, j, scalar.pf);
          if (tp.fixed) {
            gather_row_fixed(tp.planes_q, 2, map, tp.gk, tp.q, border, j, simd.pq);
            er::gather_row_fixed(tp.planes_q, 2, map, tp.gk, tp.q, border, j, scalar.pq);
          }
          for (int c = 0; c < 2; ++c) {
            REQUIRE(simd.q[c] == scalar.q[c]);
            for (int i = 0; i < ow; ++i) {
              const double r = want[(std::size_t(j) * ow + i) * 2 + c];
              worst_f = std::max(worst_f, std::fabs(simd.f[c][i] - r));
              REQUIRE(std::fabs(scalar.f[c][i] - simd.f[c][i]) <= 1e-4 * 255);
              const double rr = std::min(255.0, std::max(0.0, r));
              if (tp.fixed) worst_q = std::max(worst_q, int(std::ceil(std::fabs(simd.q[c][i] - rr) - 0.5)));
            }
          }
        }
        CHECK(worst_f <= 1e-4 * 255);  // relative to the 8-bit range
        CHECK(worst_q <= 1);           // |fixed - reference| <= 1 LSB after rounding
        }
      }
    }
  }
}

TEST_CASE("gather: tile chunks of one to eight first-tap rows, one and two channels, agree with per-tap gathers") {
  // The tile kernels take chunks of one, two and three first-tap rows through cases unrolled at
  // compile time (integer window coordinates; fixed point: three rows for one channel only) and
  // more rows through the general case. Rotations of 0-25 degrees give chunks of every row
  // count; each tiled row must equal (fixed point: exactly) or match (float: 1e-4 of the 8-bit
  // range) the same map without tiles, which fetches every tap by a gather.
  const int w = 131, h = 97, ow = 120, oh = 88;
  const auto img = test_image(w, h, 2, 255, 5);
  const std::vector<uint8_t> bytes = to_u8(img);
  const int lanes = vector_lanes32();
  if (lanes < 2) {  // StaticMap::plan_tiles makes no tiles for one lane (the scalar target)
    MESSAGE("one lane: no tiles to test");
    return;
  }
  // nearest (W = 1) takes the kernel compiled for any W (kW = 0), the others W = 2 .. 6.
  for (const char* name : {"nearest", "sacht-linear", "sacht-quadratic", "sacht-cubic", "keys", "bspline5"}) {
    const KernelDef& k = kernel(name);
    if (k.support > lanes + 1) continue;  // no tiles (two vectors cannot hold a window row)
    const Border b = Border::kHalfSymmetric;
    const BorderSpec border{b, 0.0};
    const PlaneLayout L = plane_layout_for(w, h, k.support);
    const TwoChannelPlanes tp(bytes, w, h, k, b, L);
    int row_counts[StaticMap::kMaxTileRows + 1] = {};
    for (double deg : {0.0, 3.0, 7.0, 12.0, 18.0, 25.0}) {
      CAPTURE(std::string(name));
      CAPTURE(deg);
      const StaticMap untiled(warp_map(ow, oh, w, h, deg, 1.0), k.support, L, border);
      StaticMap tiled = untiled;
      tiled.plan_tiles(lanes);
      for (int j = 0; j < oh; ++j)
        for (int c = 0; c < tiled.chunks_per_row(); ++c) ++row_counts[tiled.tile_rows()[std::size_t(j) * tiled.chunks_per_row() + c]];
      for (int channels : {1, 2}) {
        CAPTURE(channels);
        TwoChannelRows t(ow), u(ow);  // tiled, untiled
        for (int j = 0; j < oh; ++j) {
          CAPTURE(j);
          gather_row_f32(tp.planes_f, channels, tiled, tp.gk, border, j, t.pf);
          gather_row_f32(tp.planes_f, channels, untiled, tp.gk, border, j, u.pf);
          for (int c = 0; c < channels; ++c)
            for (int i = 0; i < ow; ++i) REQUIRE(std::fabs(t.f[c][i] - u.f[c][i]) <= 1e-4 * 255);
          if (tp.fixed) {
            gather_row_fixed(tp.planes_q, channels, tiled, tp.gk, tp.q, border, j, t.pq);
            gather_row_fixed(tp.planes_q, channels, untiled, tp.gk, tp.q, border, j, u.pq);
            for (int c = 0; c < channels; ++c) REQUIRE(t.q[c] == u.q[c]);
          }
        }
      }
    }
    // Every case was exercised: chunks of 1, 2 and 3 rows, and of 4 or more (the general case).
    CAPTURE(std::string(name));
    CAPTURE(lanes);
    int many = 0;
    for (int r = 4; r <= StaticMap::kMaxTileRows; ++r) many += row_counts[r];
    CHECK(row_counts[1] > 0);
    CHECK(row_counts[2] > 0);
    if (lanes >= 8) {
      CHECK(row_counts[3] > 0);
      CHECK(many > 0);
    }
  }
}

TEST_CASE("fixed-point gather: every kernel's weights keep the int32 sums in range") {
  // gather.cpp (GatherRowFixedT) bounds every int32 intermediate for l1(weights) < 2 per phase.
  for (const KernelDef& k : all_kernels()) {
    const GatherKernel gk(k);
    double l1 = 0;
    for (int p = 0; p < StaticMap::kPhases; ++p) {
      double s = 0;
      for (int t = 0; t < gk.support; ++t) s += std::abs(gk.single_q[std::size_t(p) * gk.support + t]);
      l1 = std::max(l1, s / double(1 << gk.scale_bits));
    }
    CAPTURE(std::string(k.name));
    CAPTURE(l1);
    CHECK(gk.scale_bits <= 14);
    CHECK(l1 < 2.0);
  }
}

namespace {

// Runs a Resampler on an interleaved 8-bit (or 16-bit) image and compares every channel with the
// double reference at the map's quantized positions.
template <typename T>
void check_format(PixelFormat f, int channels, Arithmetic a, const KernelDef& k, int threads) {
  const int w = 64, h = 40, ow = 58, oh = 46;
  const double peak = sizeof(T) == 2 ? 65535.0 : 255.0;
  const auto img = test_image(w, h, channels, peak, 11);
  std::vector<T> in(img.begin(), img.end()), out(std::size_t(ow) * oh * channels);
  const CoordMap raw = warp_map(ow, oh, w, h, 7.0, 1.05);
  ResamplerOptions o;
  o.arithmetic = a;
  o.threads = threads;
  Resampler r(k, f, w, h, raw, o);
  r.process(interleaved_view<const T>(in.data(), w, h, channels), interleaved_view(out.data(), ow, oh, channels));
  const PlaneLayout L = plane_layout_for(w, h, k.support);
  const StaticMap map(raw, k.support, L, o.border);
  const auto want = reference_output(img, w, h, channels, k, map.quantized_positions(), o.border);
  double worst = 0;
  for (std::size_t i = 0; i < out.size(); ++i)
    worst = std::max(worst, std::fabs(out[i] - std::min(peak, std::max(0.0, want[i]))));
  CAPTURE(std::string(pixel_format_name(f)));
  CAPTURE(std::string(arithmetic_name(r.arithmetic())));
  CHECK(worst <= 1.0);  // 8-bit: 1 LSB; 16-bit: float rounding of 65535-scale values
}

}  // namespace

TEST_CASE("Resampler: interleaved formats against the reference, fixed and float") {
  const KernelDef& k = kernel("sacht-published-quadratic");
  check_format<uint8_t>(PixelFormat::kGray8, 1, Arithmetic::kFixed, k, 1);
  check_format<uint8_t>(PixelFormat::kGray8, 1, Arithmetic::kFloat, k, 1);
  check_format<uint8_t>(PixelFormat::kRgb24, 3, Arithmetic::kFixed, k, 2);
  check_format<uint8_t>(PixelFormat::kBgr24, 3, Arithmetic::kFloat, k, 1);
  check_format<uint8_t>(PixelFormat::kRgba32, 4, Arithmetic::kAuto, k, 3);
  check_format<uint16_t>(PixelFormat::kGray16, 1, Arithmetic::kAuto, k, 1);
  check_format<uint8_t>(PixelFormat::kRgb24, 3, Arithmetic::kFixed, kernel("bspline5"), 1);
}

TEST_CASE("Resampler: YUYV and NV12 chroma is warped on its own grid with the format's siting") {
  const KernelDef& k = kernel("bspline3");
  const int w = 48, h = 36;
  // An affine warp, so the expected chroma map is known in closed form.
  const double deg = 9.0, c = std::cos(deg * M_PI / 180), s = std::sin(deg * M_PI / 180);
  auto luma_pos = [&](double u, double v) {
    const double x = u - 23.5, y = v - 17.5;
    return Point2{c * x - s * y + 23.5 + 0.3, s * x + c * y + 17.5 - 0.4};
  };
  CoordMap map;
  map.width = w;
  map.height = h;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const Point2 p = luma_pos(i, j);
      map.x.push_back(p.x);
      map.y.push_back(p.y);
    }
  const auto y_img = test_image(w, h, 1, 255, 21);
  const auto u_img = test_image(w / 2, h, 1, 255, 22);
  const auto v_img = test_image(w / 2, h, 1, 255, 23);
  const auto luma_want = [&] {
    const StaticMap sm(map, k.support, plane_layout_for(w, h, k.support), {});
    return reference_output(y_img, w, h, 1, k, sm.quantized_positions(), {});
  }();
  for (PixelFormat f : {PixelFormat::kYuyv, PixelFormat::kNv12}) {
    const int ch = f == PixelFormat::kNv12 ? h / 2 : h;
    const double oy = f == PixelFormat::kNv12 ? 0.5 : 0.0;  // MPEG-2: centred vertically
    const int sy = f == PixelFormat::kNv12 ? 2 : 1;
    // Chroma sample (i, j) sits at luma (2i, sy*j + oy); on the input likewise.
    CoordMap cmap;
    cmap.width = w / 2;
    cmap.height = ch;
    for (int j = 0; j < ch; ++j)
      for (int i = 0; i < w / 2; ++i) {
        const Point2 p = luma_pos(2.0 * i, sy * j + oy);
        cmap.x.push_back(p.x / 2);
        cmap.y.push_back((p.y - oy) / sy);
      }
    std::vector<double> uv_img(std::size_t(w / 2) * ch * 2);
    for (std::size_t i = 0; i < uv_img.size() / 2; ++i) uv_img[2 * i] = u_img[i], uv_img[2 * i + 1] = v_img[i];
    std::vector<uint8_t> in(packed_frame_bytes(f, w, h)), out(in.size());
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        if (f == PixelFormat::kYuyv) {
          in[j * 2 * w + 2 * i] = uint8_t(y_img[j * w + i]);
          if (i % 2 == 0) {
            in[j * 2 * w + 2 * i + 1] = uint8_t(u_img[j * (w / 2) + i / 2]);
            in[j * 2 * w + 2 * i + 3] = uint8_t(v_img[j * (w / 2) + i / 2]);
          }
        } else {
          in[j * w + i] = uint8_t(y_img[j * w + i]);
        }
      }
    if (f == PixelFormat::kNv12)
      for (std::size_t i = 0; i < uv_img.size(); ++i) in[std::size_t(w) * h + i] = uint8_t(uv_img[i]);
    for (Arithmetic a : {Arithmetic::kFixed, Arithmetic::kFloat}) {
      CAPTURE(std::string(pixel_format_name(f)));
      CAPTURE(std::string(arithmetic_name(a)));
      ResamplerOptions o;
      o.arithmetic = a;
      Resampler r(k, f, w, h, map, o);
      r.process(packed_frame(f, w, h, static_cast<const uint8_t*>(in.data())), packed_frame(f, w, h, out.data()));
      // YUYV's luma and chroma grids write the same output rows (each keeping the other's bytes):
      // bands of rows on several threads must give the same bytes.
      for (int threads : {2, 3}) {
        CAPTURE(threads);
        ResamplerOptions ot = o;
        ot.threads = threads;
        Resampler rt(k, f, w, h, map, ot);
        std::vector<uint8_t> out_t(out.size());
        rt.process(packed_frame(f, w, h, static_cast<const uint8_t*>(in.data())), packed_frame(f, w, h, out_t.data()));
        CHECK(out_t == out);
      }
      const StaticMap cm(cmap, k.support, plane_layout_for(w / 2, ch, k.support), {});
      const auto uv_want = reference_output(uv_img, w / 2, ch, 2, k, cm.quantized_positions(), {});
      double worst_y = 0, worst_c = 0;
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
          const double yw = std::min(255.0, std::max(0.0, luma_want[j * w + i]));
          const double yg = f == PixelFormat::kYuyv ? out[j * 2 * w + 2 * i] : out[j * w + i];
          worst_y = std::max(worst_y, std::fabs(yg - yw));
        }
      for (int j = 0; j < ch; ++j)
        for (int i = 0; i < w / 2; ++i)
          for (int cc = 0; cc < 2; ++cc) {
            const double cw = std::min(255.0, std::max(0.0, uv_want[(std::size_t(j) * (w / 2) + i) * 2 + cc]));
            const double cg = f == PixelFormat::kYuyv ? out[j * 2 * w + 4 * i + 1 + 2 * cc]
                                                      : out[std::size_t(w) * h + (std::size_t(j) * (w / 2) + i) * 2 + cc];
            worst_c = std::max(worst_c, std::fabs(cg - cw));
          }
      CHECK(worst_y <= 1.0);
      CHECK(worst_c <= 1.0);
    }
  }
}

TEST_CASE("Resampler: I420 equals NV12 with the chroma planes (de)interleaved, padded strides, any threads") {
  // I420 shares NV12's chroma grid (the NV12 case above checks that grid against the reference),
  // so its output must be NV12's byte for byte once U and V are split into two planes.
  for (const char* name : {"sacht-published-quadratic", "bspline5"}) {
    const KernelDef& k = kernel(name);
    const int w = 52, h = 38, ow = 46, oh = 30;
    const CoordMap map = warp_map(ow, oh, w, h, 11.0, 0.9);
    const auto y_img = test_image(w, h, 1, 255, 41);
    const auto uv_img = test_image(w / 2, h / 2, 2, 255, 42);
    std::vector<uint8_t> nv12_in(packed_frame_bytes(PixelFormat::kNv12, w, h));
    for (int i = 0; i < w * h; ++i) nv12_in[std::size_t(i)] = uint8_t(y_img[std::size_t(i)]);
    for (std::size_t i = 0; i < uv_img.size(); ++i) nv12_in[std::size_t(w) * h + i] = uint8_t(uv_img[i]);
    // I420 input with padded rows (stride > width) and the planes in separate buffers.
    const int ys = w + 13, cs = w / 2 + 7;
    std::vector<uint8_t> iy(std::size_t(ys) * h, 0xEE), iu(std::size_t(cs) * (h / 2), 0xEE), iv(iu.size(), 0xEE);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) iy[std::size_t(j) * ys + i] = uint8_t(y_img[std::size_t(j) * w + i]);
    for (int j = 0; j < h / 2; ++j)
      for (int i = 0; i < w / 2; ++i) {
        iu[std::size_t(j) * cs + i] = uint8_t(uv_img[(std::size_t(j) * (w / 2) + i) * 2]);
        iv[std::size_t(j) * cs + i] = uint8_t(uv_img[(std::size_t(j) * (w / 2) + i) * 2 + 1]);
      }
    ConstFrameView in;
    in.format = PixelFormat::kI420;
    in.width = w;
    in.height = h;
    in.plane[0] = iy.data();
    in.plane[1] = iu.data();
    in.plane[2] = iv.data();
    in.stride[0] = ys;
    in.stride[1] = in.stride[2] = cs;
    for (Arithmetic a : {Arithmetic::kFixed, Arithmetic::kFloat}) {
      for (int threads : {1, 3}) {
        CAPTURE(std::string(name));
        CAPTURE(std::string(arithmetic_name(a)));
        CAPTURE(threads);
        ResamplerOptions o;
        o.arithmetic = a;
        o.threads = threads;
        Resampler nv(k, PixelFormat::kNv12, w, h, map, o);
        Resampler i4(k, PixelFormat::kI420, w, h, map, o);
        std::vector<uint8_t> nv_out(packed_frame_bytes(PixelFormat::kNv12, ow, oh));
        nv.process(packed_frame(PixelFormat::kNv12, w, h, static_cast<const uint8_t*>(nv12_in.data())),
                   packed_frame(PixelFormat::kNv12, ow, oh, nv_out.data()));
        // Packed I420 output, and a padded one (the padding must stay untouched).
        std::vector<uint8_t> packed_out(packed_frame_bytes(PixelFormat::kI420, ow, oh));
        g_allocations = 0;
        g_count_allocations = true;
        i4.process(in, packed_frame(PixelFormat::kI420, ow, oh, packed_out.data()));
        g_count_allocations = false;
        CHECK(g_allocations.load() == 0);
        const int oys = ow + 5, ocs = ow / 2 + 3;
        std::vector<uint8_t> py(std::size_t(oys) * oh, 0x5A), pu(std::size_t(ocs) * (oh / 2), 0x5A), pv(pu.size(), 0x5A);
        FrameView out;
        out.format = PixelFormat::kI420;
        out.width = ow;
        out.height = oh;
        out.plane[0] = py.data();
        out.plane[1] = pu.data();
        out.plane[2] = pv.data();
        out.stride[0] = oys;
        out.stride[1] = out.stride[2] = ocs;
        i4.process(in, out);
        const std::size_t luma = std::size_t(ow) * oh, cw = std::size_t(ow / 2);
        int bad = 0, bad_pad = 0;
        for (int j = 0; j < oh; ++j)
          for (int i = 0; i < oys; ++i) {
            const uint8_t got = py[std::size_t(j) * oys + i];
            if (i >= ow) bad_pad += got != 0x5A;
            else bad += got != nv_out[std::size_t(j) * ow + i] || packed_out[std::size_t(j) * ow + i] != got;
          }
        for (int j = 0; j < oh / 2; ++j)
          for (std::size_t i = 0; i < std::size_t(ocs); ++i) {
            const uint8_t gu = pu[std::size_t(j) * ocs + i], gv = pv[std::size_t(j) * ocs + i];
            if (i >= cw) {
              bad_pad += (gu != 0x5A) + (gv != 0x5A);
              continue;
            }
            const uint8_t wu = nv_out[luma + (j * cw + i) * 2], wv = nv_out[luma + (j * cw + i) * 2 + 1];
            bad += (gu != wu) + (gv != wv);
            bad += (packed_out[luma + j * cw + i] != wu) + (packed_out[luma + luma / 4 + j * cw + i] != wv);
          }
        CHECK(bad == 0);
        CHECK(bad_pad == 0);
      }
    }
  }
}

TEST_CASE("I420: plane layout, names and size rules") {
  CHECK(packed_frame_bytes(PixelFormat::kI420, 8, 6) == 72);
  std::vector<uint8_t> buf(72);
  const FrameView f = packed_frame(PixelFormat::kI420, 8, 6, buf.data());
  CHECK(f.plane[1] == buf.data() + 48);
  CHECK(f.plane[2] == buf.data() + 60);
  CHECK(f.stride[0] == 8);
  CHECK(f.stride[1] == 4);
  CHECK(f.stride[2] == 4);
  CHECK(as_const(f).plane[2] == f.plane[2]);
  CHECK(as_const(f).stride[2] == 4);
  CHECK(plane_count(PixelFormat::kI420) == 3);
  CHECK(plane_count(PixelFormat::kNv12) == 2);
  CHECK(plane_count(PixelFormat::kRgb24) == 1);
  PixelFormat p = PixelFormat::kGray8;
  CHECK(parse_pixel_format("YU12", &p));
  CHECK(p == PixelFormat::kI420);
  CHECK(std::string(pixel_format_name(PixelFormat::kI420)) == "i420");
  CHECK(std::string(frame_size_problem(PixelFormat::kI420, 8, 5)) == "I420 needs an even width and height");
  const KernelDef& k = kernel("bspline3");
  CHECK_THROWS_WITH_AS(Resampler(k, PixelFormat::kI420, 10, 9, warp_map(10, 10, 10, 9, 0, 1)),
                       doctest::Contains("even width and height"), std::invalid_argument);
  Resampler r(k, PixelFormat::kI420, 10, 10, warp_map(10, 10, 10, 10, 0, 1));
  std::vector<uint8_t> a(150), b(150);
  ConstFrameView in = packed_frame(PixelFormat::kI420, 10, 10, static_cast<const uint8_t*>(a.data()));
  in.plane[2] = nullptr;
  CHECK_THROWS_WITH_AS(r.process(in, packed_frame(PixelFormat::kI420, 10, 10, b.data())),
                       doctest::Contains("null plane"), std::invalid_argument);
}

TEST_CASE("Resampler: bit-identical output for 1 and 4 threads, and no allocation per frame") {
  const KernelDef& k = kernel("sacht-published-quadratic");
  const int w = 96, h = 70;
  const auto img = test_image(w, h, 3, 255, 31);
  const std::vector<uint8_t> in(img.begin(), img.end());
  const CoordMap map = warp_map(w, h, w, h, 7.0, 1.0);
  for (Arithmetic a : {Arithmetic::kFixed, Arithmetic::kFloat}) {
    std::vector<uint8_t> out1(in.size()), out4(in.size());
    ResamplerOptions o;
    o.arithmetic = a;
    Resampler r1(k, PixelFormat::kRgb24, w, h, map, o);
    o.threads = 4;
    Resampler r4(k, PixelFormat::kRgb24, w, h, map, o);
    r1.process(interleaved_view<const uint8_t>(in.data(), w, h, 3), interleaved_view(out1.data(), w, h, 3));
    g_allocations = 0;
    g_count_allocations = true;
    for (int frame = 0; frame < 3; ++frame)
      r4.process(interleaved_view<const uint8_t>(in.data(), w, h, 3), interleaved_view(out4.data(), w, h, 3));
    g_count_allocations = false;
    CHECK(g_allocations.load() == 0);
    CHECK(out1 == out4);
    CHECK(r4.map_bytes_per_pixel() <= 8.0);
  }
}

TEST_CASE("Resampler: a channel's prefilter split into pieces across threads, bit-identical for 1 to 4 threads") {
  // 1100 rows: two prefilter pieces per channel, so two threads share a gray frame's prefilter.
  const KernelDef& k = kernel("sacht-cubic");
  const int w = 48, h = 1100;
  for (PixelFormat f : {PixelFormat::kGray8, PixelFormat::kRgb24}) {
    const int ch = f == PixelFormat::kGray8 ? 1 : 3;
    const auto img = test_image(w, h, ch, 255, 33);
    const std::vector<uint8_t> in(img.begin(), img.end());
    const CoordMap map = warp_map(w, h, w, h, 3.0, 1.0);
    for (Arithmetic a : {Arithmetic::kFixed, Arithmetic::kFloat}) {
      CAPTURE(ch);
      CAPTURE(int(a));
      std::vector<uint8_t> want(in.size());
      ResamplerOptions o;
      o.arithmetic = a;
      Resampler r1(k, f, w, h, map, o);
      r1.process(interleaved_view<const uint8_t>(in.data(), w, h, ch), interleaved_view(want.data(), w, h, ch));
      // Against the double reference, so that the pieces are checked for what they compute too.
      const std::vector<double> samples(in.begin(), in.end());
      const auto ref = reference_output(samples, w, h, ch, k, StaticMap(map, k.support, plane_layout_for(w, h, k.support), {}).quantized_positions(), {});
      double worst = 0;
      for (std::size_t i = 0; i < want.size(); ++i) worst = std::max(worst, std::fabs(want[i] - std::min(255.0, std::max(0.0, ref[i]))));
      CHECK(worst <= 1.0);
      for (int threads : {2, 3, 4}) {
        CAPTURE(threads);
        o.threads = threads;
        Resampler rt(k, f, w, h, map, o);
        std::vector<uint8_t> got(in.size());
        rt.process(interleaved_view<const uint8_t>(in.data(), w, h, ch), interleaved_view(got.data(), w, h, ch));
        CHECK(got == want);
      }
    }
  }
}

TEST_CASE("phase quantization to 1/256 pixel costs at most 0.05 dB: PSNR >= 50 dB against exact phases") {
  const int w = 80, h = 60;
  const auto img = test_image(w, h, 1, 255, 41);
  for (const char* name : {"sacht-published-quadratic", "sacht-published-linear", "bspline3"}) {
    const KernelDef& k = kernel(name);
    const CoordMap exact = warp_map(w, h, w, h, 7.0, 1.0);
    const StaticMap sm(exact, k.support, plane_layout_for(w, h, k.support), {});
    const auto a = reference_output(img, w, h, 1, k, exact, {});
    const auto b = reference_output(img, w, h, 1, k, sm.quantized_positions(), {});
    double se = 0;
    for (std::size_t i = 0; i < a.size(); ++i) se += (a[i] - b[i]) * (a[i] - b[i]);
    const double psnr = 10 * std::log10(255.0 * 255.0 / (se / double(a.size())));
    CAPTURE(std::string(name));
    MESSAGE(std::string(name) << ": phase quantization PSNR " << psnr << " dB");
    CHECK(psnr >= 50.0);
  }
}

TEST_CASE("FIR part of a prefilter: float and fixed agree with the reference") {
  // A kernel with both parts (not among the generated ones): cardinal cubic B-spline IFIR with a
  // sharpening FIR in front.
  auto owned = testk::make_kernel("fir-test", 3, 4, [](double x) { return testk::bspline(3, x); },
                                  {1.0 / 6, 4.0 / 6, 1.0 / 6}, {-0.1, 1.2, -0.1}, 4);
  const KernelDef& k = owned->def;
  const int w = 33, h = 27;
  const auto img = test_image(w, h, 1, 255, 51);
  const auto bytes = to_u8(img);
  const PlaneLayout L = plane_layout_for(w, h, 4);
  const LinePlan rows(k, w, Border::kHalfSymmetric), cols(k, h, Border::kHalfSymmetric);
  std::vector<float> pf(L.elements()), scratch(prefilter_scratch_elements(L, cols));
  const ChannelSource src{bytes.data(), w, 1, 1};
  prefilter_f32(src, rows, cols, L, pf.data(), scratch.data());
  std::vector<double> exact = img;
  rr::prefilter(interleaved_view(exact.data(), w, h, 1), k, {});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) REQUIRE(pf[L.index(x, y)] == doctest::Approx(exact[y * w + x]).epsilon(1e-5).scale(255));
  const FixedFormat q = fixed_format_for(rows, cols, 14);
  std::vector<int16_t> simd(L.elements()), ref(L.elements());
  std::vector<int32_t> iscratch(prefilter_scratch_elements(L, cols));
  prefilter_fixed(src, rows, cols, q, L, iscratch.data(), simd.data());
  er::prefilter_fixed(src, rows, cols, q, L, iscratch.data(), ref.data());
  CHECK(simd == ref);
}

TEST_CASE("Resampler rejects bad input with a message") {
  const KernelDef& k = kernel("bspline3");
  CoordMap map = warp_map(10, 10, 10, 10, 0, 1);
  CHECK_THROWS_WITH_AS(Resampler(k, PixelFormat::kYuyv, 11, 10, map), doctest::Contains("even width"),
                       std::invalid_argument);
  ResamplerOptions o;
  o.arithmetic = Arithmetic::kFixed;
  CHECK_THROWS_AS(Resampler(k, PixelFormat::kGray16, 10, 10, map, o), std::invalid_argument);
  o.arithmetic = Arithmetic::kAuto;
  o.threads = 0;
  CHECK_THROWS_AS(Resampler(k, PixelFormat::kGray8, 10, 10, map, o), std::invalid_argument);
  map.x[3] = std::nan("");
  CHECK_THROWS_WITH_AS(Resampler(k, PixelFormat::kGray8, 10, 10, map), doctest::Contains("(3, 0)"),
                       std::invalid_argument);
  Resampler r(k, PixelFormat::kGray8, 10, 10, warp_map(10, 10, 10, 10, 0, 1));
  std::vector<uint8_t> a(100), b(120);
  CHECK_THROWS_AS(r.process(interleaved_view<const uint8_t>(a.data(), 10, 10, 1), interleaved_view(b.data(), 12, 10, 1)),
                  std::invalid_argument);
  CHECK_THROWS_AS(r.process(interleaved_view<const uint8_t>(a.data(), 10, 10, 3), interleaved_view(b.data(), 10, 10, 1)),
                  std::invalid_argument);
}

TEST_CASE("Resampler refuses to run on a wider SIMD target than it was prepared for") {
  // Its prefilter scratch is sized for the vector width at construction; a wider target forced
  // afterwards must be refused, not overrun the buffers. Narrower is fine.
  const std::string started = active_simd_target();
  const std::vector<std::string> targets = available_simd_targets();  // best (widest) first
  std::string narrow;
  for (const std::string& t : targets)
    if (t == "SSE4" || t == "NEON" || t == "SSSE3") narrow = t;
  if (narrow.empty() || targets.size() < 2) return;  // nothing wider to switch to
  REQUIRE(force_simd_target(narrow));
  const int narrow_lanes = vector_lanes32();
  const KernelDef& k = kernel("bspline3");
  Resampler r(k, PixelFormat::kGray8, 40, 30, warp_map(40, 30, 40, 30, 3, 1));
  std::vector<uint8_t> a(40 * 30, 7), b(40 * 30);
  CHECK_NOTHROW(r.process(interleaved_view<const uint8_t>(a.data(), 40, 30, 1), interleaved_view(b.data(), 40, 30, 1)));
  REQUIRE(force_simd_target(targets.front()));
  if (vector_lanes32() > narrow_lanes) {
    CHECK_THROWS_WITH_AS(r.process(interleaved_view<const uint8_t>(a.data(), 40, 30, 1), interleaved_view(b.data(), 40, 30, 1)),
                         doctest::Contains("construct it again"), std::logic_error);
  }
  force_simd_target(started == targets.front() ? "" : started);
}

TEST_CASE("unpack_row / pack_row equal their scalar definitions for every step and tail") {
  for (int step = 1; step <= 4; ++step) {
    for (int n : {1, 7, 64, 131}) {
      std::vector<uint8_t> src(std::size_t(n) * step);
      for (std::size_t i = 0; i < src.size(); ++i) src[i] = uint8_t(i * 37 + step);
      std::vector<int> offsets;
      for (int c = 0; c < step; ++c) offsets.push_back(step - 1 - c);  // any order
      std::vector<std::vector<uint8_t>> a(step, std::vector<uint8_t>(n)), b = a;
      std::vector<uint8_t*> pa, pb;
      for (int c = 0; c < step; ++c) pa.push_back(a[c].data()), pb.push_back(b[c].data());
      unpack_row(src.data(), step, offsets.data(), step, n, pa.data());
      er::unpack_row(src.data(), step, offsets.data(), step, n, pb.data());
      CHECK(a == b);
      CHECK(a[0][n - 1] == src[std::size_t(n - 1) * step + step - 1]);
      std::vector<uint8_t> o1(src.size()), o2(src.size());
      std::vector<const uint8_t*> ca(pa.begin(), pa.end());
      pack_row(ca.data(), step, n, o1.data());
      er::pack_row(ca.data(), step, n, o2.data());
      CHECK(o1 == o2);
      // The float path's one-pass round-and-interleave equals convert_f32_to_u8 then pack_row,
      // also for values out of range and at rounding ties (x.5 goes to even).
      std::vector<std::vector<float>> f(step, std::vector<float>(n));
      std::vector<const float*> pf;
      for (int c = 0; c < step; ++c) {
        for (int i = 0; i < n; ++i) f[c][i] = float((i * 53 + c * 17) % 601) * 0.5f - 20.25f + (i % 5 == 0 ? 0.25f : 0.0f);  // -20.25 .. 279.75
        pf.push_back(f[c].data());
      }
      std::vector<std::vector<uint8_t>> u(step, std::vector<uint8_t>(n));
      std::vector<const uint8_t*> pu;
      for (int c = 0; c < step; ++c) {
        rt_resample::reference::convert_f32_to_u8(f[c].data(), u[c].data(), std::size_t(n));
        pu.push_back(u[c].data());
      }
      std::vector<uint8_t> want(src.size()), got(src.size()), got_ref(src.size());
      er::pack_row(pu.data(), step, n, want.data());
      pack_row_f32(pf.data(), step, n, got.data());
      er::pack_row_f32(pf.data(), step, n, got_ref.data());
      CHECK(got == want);
      CHECK(got_ref == want);
    }
  }
}

TEST_CASE("pack_yuyv_row(_f32) equal their scalar definitions, and the definition is Y0 U Y1 V") {
  for (int pairs : {1, 7, 64, 131}) {
    CAPTURE(pairs);
    const std::size_t np = std::size_t(pairs);
    std::vector<uint8_t> y(2 * np), u(np), v(np);
    std::vector<float> yf(y.size()), uf(u.size()), vf(v.size());
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = uint8_t(i * 29 + 3), yf[i] = float(i % 613) * 0.5f - 20.25f;
    for (std::size_t i = 0; i < u.size(); ++i) {
      u[i] = uint8_t(i * 41 + 7), v[i] = uint8_t(i * 13 + 200);
      uf[i] = float((i * 7) % 577) * 0.5f - 10.5f, vf[i] = float((i * 11) % 601) * 0.5f - 20.0f;  // ties, < 0, > 255
    }
    std::vector<uint8_t> got(4 * np), want(got.size());
    pack_yuyv_row(y.data(), u.data(), v.data(), pairs, got.data());
    er::pack_yuyv_row(y.data(), u.data(), v.data(), pairs, want.data());
    CHECK(got == want);
    for (int i = 0; i < pairs; ++i) {
      CHECK(want[4 * i] == y[2 * i]);
      CHECK(want[4 * i + 1] == u[i]);
      CHECK(want[4 * i + 2] == y[2 * i + 1]);
      CHECK(want[4 * i + 3] == v[i]);
    }
    // From float: convert_f32_to_u8's rounding, then the same interleaving.
    std::vector<uint8_t> y8(y.size()), u8(u.size()), v8(v.size());
    rt_resample::reference::convert_f32_to_u8(yf.data(), y8.data(), y8.size());
    rt_resample::reference::convert_f32_to_u8(uf.data(), u8.data(), u8.size());
    rt_resample::reference::convert_f32_to_u8(vf.data(), v8.data(), v8.size());
    er::pack_yuyv_row(y8.data(), u8.data(), v8.data(), pairs, want.data());
    std::vector<uint8_t> got_f(got.size()), ref_f(got.size());
    pack_yuyv_row_f32(yf.data(), uf.data(), vf.data(), pairs, got_f.data());
    er::pack_yuyv_row_f32(yf.data(), uf.data(), vf.data(), pairs, ref_f.data());
    CHECK(got_f == want);
    CHECK(ref_f == want);
  }
}

TEST_CASE("streaming prefilter: several vertical bands agree with the exact whole-column solve") {
  // Tall enough for several kVerticalBand sweeps with their look-ahead.
  const int w = 21, h = 300;
  const auto img = test_image(w, h, 1, 255, 61);
  const auto bytes = to_u8(img);
  for (const char* name : {"sacht-cubic", "sacht-quadratic", "bspline3"}) {
    const KernelDef& k = kernel(name);
    CAPTURE(std::string(name));
    const PlaneLayout L = plane_layout_for(w, h, k.support);
    const LinePlan rows(k, w, Border::kHalfSymmetric), cols(k, h, Border::kHalfSymmetric);
    CHECK(cols.settle_rows > 5);
    CHECK(cols.settle_rows < 80);
    std::vector<float> pf(L.elements()), scratch(prefilter_scratch_elements(L, cols));
    const ChannelSource src{bytes.data(), w, 1, 1};
    prefilter_f32(src, rows, cols, L, pf.data(), scratch.data());
    std::vector<double> exact = img;
    rr::prefilter(interleaved_view(exact.data(), w, h, 1), k, {});
    double peak = 0, worst = 0;
    for (double v : exact) peak = std::max(peak, std::fabs(v));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) worst = std::max(worst, std::fabs(pf[L.index(x, y)] - exact[y * w + x]));
    CHECK(worst <= 1e-5 * peak);
    const FixedFormat q = fixed_format_for(rows, cols, 14);
    std::vector<int16_t> simd(L.elements()), ref(L.elements());
    std::vector<int32_t> iscratch(prefilter_scratch_elements(L, cols));
    prefilter_fixed(src, rows, cols, q, L, iscratch.data(), simd.data());
    er::prefilter_fixed(src, rows, cols, q, L, iscratch.data(), ref.data());
    CHECK(simd == ref);
    double worst_q = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        worst_q = std::max(worst_q, std::fabs(simd[L.index(x, y)] / double(1 << q.coeff_bits) - exact[y * w + x]));
    CHECK(worst_q <= 0.5 / (1 << q.coeff_bits) + 0.03);
  }
}

TEST_CASE("grayf32: float samples through the float path, unrounded and unclamped, against the reference") {
  // Values well outside [0, 255] with fractional parts: the float format must neither round nor
  // clamp (nor scale) them. w = 61 is no multiple of any vector length: the tails run too.
  const int w = 61, h = 43, ow = 57, oh = 49;
  auto img = test_image(w, h, 1, 255, 71);
  for (std::size_t i = 0; i < img.size(); ++i) img[i] = img[i] * 3.7 - 300.0 + 0.001 * double(i % 97);
  double lo = img[0], hi = img[0];
  for (double v : img) lo = std::min(lo, v), hi = std::max(hi, v);
  const double range = hi - lo;
  const std::vector<float> in(img.begin(), img.end());
  img.assign(in.begin(), in.end());  // the reference sees exactly the float samples
  for (const char* name : {"sacht-published-quadratic", "bspline3", "bspline5", "keys"}) {
    const KernelDef& k = kernel(name);
    for (Border b : kBorders) {
      CAPTURE(std::string(name));
      CAPTURE(int(b));
      const BorderSpec border{b, -123.25};
      // The prefilter alone: SIMD kernel and its scalar definition against the double reference.
      const PlaneLayout L = plane_layout_for(w, h, k.support);
      const LinePlan rows(k, w, b), cols(k, h, b);
      std::vector<float> simd(L.elements()), ref(L.elements()), scratch(prefilter_scratch_elements(L, cols));
      const ChannelSource src{reinterpret_cast<const uint8_t*>(in.data()), std::ptrdiff_t(w) * 4, 4, 4};
      prefilter_f32(src, rows, cols, L, simd.data(), scratch.data());
      er::prefilter_f32(src, rows, cols, L, ref.data(), scratch.data());
      std::vector<double> exact = img;
      rr::prefilter(interleaved_view(exact.data(), w, h, 1), k, border);
      double peak = 0;
      for (double v : exact) peak = std::max(peak, std::fabs(v));
      double worst_p = 0, worst_r = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          worst_p = std::max(worst_p, std::fabs(simd[L.index(x, y)] - exact[std::size_t(y) * w + x]));
          worst_r = std::max(worst_r, std::fabs(ref[L.index(x, y)] - exact[std::size_t(y) * w + x]));
        }
      CHECK(worst_p <= 1e-5 * peak);
      CHECK(worst_r <= 1e-5 * peak);

      // The whole Resampler, with a far-outside pixel (border rule / fill).
      CoordMap raw = warp_map(ow, oh, w, h, 11.0, 0.97);
      raw.x[7] = kOutsideCoordinate;
      ResamplerOptions o;
      o.border = border;
      o.threads = b == Border::kClamp ? 3 : 1;  // bands of rows: the same values
      Resampler r(k, PixelFormat::kGrayF32, w, h, raw, o);
      CHECK(r.arithmetic() == Arithmetic::kFloat);
      std::vector<float> out(std::size_t(ow) * oh);
      r.process(interleaved_view<const float>(in.data(), w, h, 1), interleaved_view(out.data(), ow, oh, 1));
      const StaticMap map(raw, k.support, L, border);
      const auto want = reference_output(img, w, h, 1, k, map.quantized_positions(), border);
      double worst = 0;
      bool below = false, above = false;
      for (std::size_t i = 0; i < out.size(); ++i) {
        worst = std::max(worst, std::fabs(double(out[i]) - want[i]));
        below = below || out[i] < 0.0f;
        above = above || out[i] > 255.0f;
      }
      CHECK(worst <= 1e-4 * range);
      CHECK(below);  // not clamped to [0, 255]
      CHECK(above);
      if (b == Border::kConstant) CHECK(out[7] == -123.25f);
    }
  }
}

TEST_CASE("grayf32: a strided float channel (step != 4) reads the same samples") {
  // Channel 1 of interleaved float pairs: the prefilter's scalar load path.
  const int w = 37, h = 29;
  const auto img = test_image(w, h, 2, 255, 73);
  const std::vector<float> pairs(img.begin(), img.end());
  std::vector<float> plane1(std::size_t(w) * h);
  for (std::size_t i = 0; i < plane1.size(); ++i) plane1[i] = pairs[2 * i + 1];
  const KernelDef& k = kernel("sacht-published-quadratic");
  const PlaneLayout L = plane_layout_for(w, h, k.support);
  const LinePlan rows(k, w, Border::kHalfSymmetric), cols(k, h, Border::kHalfSymmetric);
  std::vector<float> a(L.elements()), b(L.elements()), scratch(prefilter_scratch_elements(L, cols));
  const ChannelSource strided{reinterpret_cast<const uint8_t*>(pairs.data()) + 4, std::ptrdiff_t(w) * 8, 8, 4};
  const ChannelSource planar{reinterpret_cast<const uint8_t*>(plane1.data()), std::ptrdiff_t(w) * 4, 4, 4};
  prefilter_f32(strided, rows, cols, L, a.data(), scratch.data());
  prefilter_f32(planar, rows, cols, L, b.data(), scratch.data());
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, double(std::fabs(a[i] - b[i])));
  CHECK(worst <= 1e-5 * 255);
}

TEST_CASE("grayf32: fixed point refuses float samples with a message") {
  const KernelDef& k = kernel("bspline3");
  const CoordMap map = warp_map(10, 10, 10, 10, 0, 1);
  ResamplerOptions o;
  o.arithmetic = Arithmetic::kFixed;
  CHECK_THROWS_WITH_AS(Resampler(k, PixelFormat::kGrayF32, 10, 10, map, o), doctest::Contains("grayf32 uses float"),
                       std::invalid_argument);
  const PlaneLayout L = plane_layout_for(10, 10, k.support);
  const LinePlan rows(k, 10, Border::kHalfSymmetric), cols(k, 10, Border::kHalfSymmetric);
  const FixedFormat q = fixed_format_for(rows, cols, 14);
  std::vector<float> f(100, 1.0f);
  std::vector<int32_t> scratch(prefilter_scratch_elements(L, cols));
  std::vector<int16_t> plane(L.elements());
  const ChannelSource src{reinterpret_cast<const uint8_t*>(f.data()), 40, 4, 4};
  CHECK_THROWS_AS(prefilter_fixed(src, rows, cols, q, L, scratch.data(), plane.data()), std::invalid_argument);
  CHECK_THROWS_AS(er::prefilter_fixed(src, rows, cols, q, L, scratch.data(), plane.data()), std::invalid_argument);
  PixelFormat parsed = PixelFormat::kGray8;
  CHECK(parse_pixel_format("GrayF32", &parsed));
  CHECK(parsed == PixelFormat::kGrayF32);
  CHECK(sample_bytes(PixelFormat::kGrayF32) == 4);
  CHECK(packed_frame_bytes(PixelFormat::kGrayF32, 5, 3) == 60);
  // A uint8 image for a float Resampler is refused, not misread.
  Resampler r(k, PixelFormat::kGrayF32, 10, 10, map);
  std::vector<uint8_t> a(100), b(100);
  CHECK_THROWS_AS(r.process(interleaved_view<const uint8_t>(a.data(), 10, 10, 1), interleaved_view(b.data(), 10, 10, 1)),
                  std::invalid_argument);
}

TEST_CASE("FIR part on lines shorter than the FIR: SIMD equals its scalar definition, float near the reference") {
  // The FIR pass skips the border lookup away from the ends; lines of 1 to 2r + 2 samples are all
  // ends. sacht-cubic-stable has a width-5 FIR part in front of its IFIR.
  const KernelDef& k = kernel("sacht-cubic-stable");
  REQUIRE(k.fir_taps == 5);
  for (int w : {1, 2, 3, 4, 5, 6, 9})
    for (int h : {1, 2, 5, 6, 17}) {
      CAPTURE(w);
      CAPTURE(h);
      const auto img = test_image(w, h, 1, 255, 7);
      const auto bytes = to_u8(img);
      const PlaneLayout L = plane_layout_for(w, h, k.support);
      const LinePlan rows(k, w, Border::kHalfSymmetric), cols(k, h, Border::kHalfSymmetric);
      const ChannelSource src{bytes.data(), w, 1, 1};
      std::vector<float> pf(L.elements()), scratch(prefilter_scratch_elements(L, cols));
      prefilter_f32(src, rows, cols, L, pf.data(), scratch.data());
      std::vector<double> exact = img;
      rr::prefilter(interleaved_view(exact.data(), w, h, 1), k, {});
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          REQUIRE(pf[L.index(x, y)] == doctest::Approx(exact[y * w + x]).epsilon(1e-5).scale(255));
      if (!fixed_point_accepted(k, rows, cols, 14)) continue;
      const FixedFormat q = fixed_format_for(rows, cols, 14);
      std::vector<int16_t> simd(L.elements()), ref(L.elements());
      std::vector<int32_t> iscratch(prefilter_scratch_elements(L, cols));
      prefilter_fixed(src, rows, cols, q, L, iscratch.data(), simd.data());
      er::prefilter_fixed(src, rows, cols, q, L, iscratch.data(), ref.data());
      CHECK(same_padded_plane(simd, ref, L));
    }
}
