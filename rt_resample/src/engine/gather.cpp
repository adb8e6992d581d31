// Gather-and-weight of one output row over a StaticMap (stages.h), float32 and fixed point.
//
// One vector holds N consecutive output pixels. Float: tap weights by Horner from the quantized
// phase, one gather per tap and channel. Fixed point: the taps of a row are fetched two at a time
// (one 32-bit lookup or gather yields two adjacent int16 coefficients) and weighted by a pairwise
// int16 x int16 -> int32 multiply-add with the packed weight pair of the phase (one gather from a
// 1-2 KiB table per pair); the row sums are rounded to the coefficient's Q format and weighted
// vertically in int32. Pixels in the map's exception list (taps beyond the padding, or outside for
// Border::kConstant) are recomputed afterwards with the border rule by the scalar code below,
// which is also the reference.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "rt_resample/engine/stages.h"
#include "src/engine/plane_util.h"

// Scalar pieces, compiled once (foreach_target.h re-includes this file per target).
#ifndef RT_RESAMPLE_ENGINE_GATHER_SCALAR_ONCE
#define RT_RESAMPLE_ENGINE_GATHER_SCALAR_ONCE
namespace rt_resample {
namespace engine {
namespace detail {

// extend_index for the taps of an exception, whose first tap the map stored reduced by the rule's
// period: the taps then lie within one period of the image, where mirroring is a subtraction
// (extend_index's general form needs a division).
inline int extend_tap(long i, long n, Border mode) {
  if (i >= 0 && i < n) return int(i);
  switch (mode) {
    case Border::kClamp:
      return i < 0 ? 0 : int(n - 1);
    case Border::kWholeSymmetric:
      if (n > 1 && i < 0 && i > -n) return int(-i);
      if (n > 1 && i >= n && i < 2 * n - 1) return int(2 * n - 2 - i);
      break;
    default:  // half-symmetric (and kConstant's inside)
      if (i < 0 && i >= -n) return int(-1 - i);
      if (i >= n && i < 2 * n) return int(2 * n - 1 - i);
      break;
  }
  return int(extend_index(i, n, mode));
}

// Float weights of the W taps at phase s (Horner, the SIMD kernels' order of operations).
inline void weights_f32(const GatherKernel& k, float s, float* w) {
  const int W = k.support, N = k.degree;
  for (int t = 0; t < W; ++t) {
    const float* c = k.pieces.data() + (W - 1 - t) * (N + 1);
    float v = c[N];
    for (int i = N - 1; i >= 0; --i) v = v * s + c[i];
    w[t] = v;
  }
}

inline int32_t first_tap_x(const StaticMap& m, int32_t offset) {
  return int32_t(offset % m.layout().stride) - m.layout().pad;
}
inline int32_t first_tap_y(const StaticMap& m, int32_t offset) {
  return int32_t(offset / m.layout().stride) - m.layout().pad;
}

// One pixel with the border rule (taps extended by extend_index), float.
inline void pixel_f32(const float* const* planes, int channels, const StaticMap& map,
                      const GatherKernel& k, Border mode, int32_t kx, int32_t ky, uint16_t phase,
                      float* value) {
  const PlaneLayout& l = map.layout();
  float wx[16], wy[16];
  weights_f32(k, float(phase & 255) * (1.0f / 256), wx);
  weights_f32(k, float(phase >> 8) * (1.0f / 256), wy);
  const int W = k.support;
  for (int c = 0; c < channels; ++c) {
    float acc = 0;
    for (int ty = 0; ty < W; ++ty) {
      const int y = extend_tap(ky + ty, l.height, mode);
      float r = 0;
      for (int tx = 0; tx < W; ++tx) r += wx[tx] * planes[c][l.index(extend_tap(kx + tx, l.width, mode), y)];
      acc += wy[ty] * r;
    }
    value[c] = acc;
  }
}

// One pixel, fixed point: exactly the SIMD kernel's integer arithmetic.
inline void pixel_fixed(const int16_t* const* planes, int channels, const StaticMap& map,
                        const GatherKernel& k, const FixedFormat& q, Border mode, int32_t kx,
                        int32_t ky, uint16_t phase, uint8_t* value) {
  const PlaneLayout& l = map.layout();
  const int W = k.support, sb = k.scale_bits;
  const int32_t* wx = k.single_q.data() + (phase & 255) * W;
  const int32_t* wy = k.single_q.data() + (phase >> 8) * W;
  const int out_shift = q.coeff_bits + sb;
  for (int c = 0; c < channels; ++c) {
    int32_t acc = 0;
    for (int ty = 0; ty < W; ++ty) {
      const int y = extend_tap(ky + ty, l.height, mode);
      int32_t h = 0;
      for (int tx = 0; tx < W; ++tx) h += wx[tx] * planes[c][l.index(extend_tap(kx + tx, l.width, mode), y)];
      acc += round_shift(h, sb) * wy[ty];
    }
    const int32_t v = round_shift(acc, out_shift);
    value[c] = uint8_t(std::min(255, std::max(0, v)));
  }
}

inline uint8_t fill_u8(double fill) {
  return uint8_t(std::lround(std::min(255.0, std::max(0.0, fill))));
}

// Visits the exception pixels of output row `row` with i0 <= i < i1: visit(i, p, outside), p the
// pixel's index in the map.
template <class Visit>
void for_each_exception(const StaticMap& map, int row, int i0, int i1, const Visit& visit) {
  const auto& ex = map.exceptions();
  for (std::size_t e = map.row_first(row); e < map.row_first(row + 1); ++e) {
    const int32_t first = std::max(ex[e].pixel, row * map.width() + i0);
    const int32_t last = std::min(ex[e].pixel + ex[e].count, row * map.width() + i1);
    for (int32_t p = first; p < last; ++p) visit(p - row * map.width(), p, ex[e].outside != 0);
  }
}

void exceptions_f32(const float* const* planes, int channels, const StaticMap& map,
                    const GatherKernel& k, BorderSpec border, int row, int i0, int i1, float* const* out) {
  const Border mode = border.mode == Border::kConstant ? Border::kHalfSymmetric : border.mode;
  float v[8];
  for_each_exception(map, row, i0, i1, [&](int i, int32_t p, bool outside) {
    if (outside) {
      for (int c = 0; c < channels; ++c) out[c][i] = float(border.fill);
      return;
    }
    const int32_t o = map.offsets()[p];
    pixel_f32(planes, channels, map, k, mode, StaticMap::first_tap_x(o), StaticMap::first_tap_y(o),
              map.phases()[p], v);
    for (int c = 0; c < channels; ++c) out[c][i] = v[c];
  });
}

void exceptions_fixed(const int16_t* const* planes, int channels, const StaticMap& map,
                      const GatherKernel& k, const FixedFormat& q, BorderSpec border, int row,
                      int i0, int i1, uint8_t* const* out) {
  const Border mode = border.mode == Border::kConstant ? Border::kHalfSymmetric : border.mode;
  uint8_t v[8];
  for_each_exception(map, row, i0, i1, [&](int i, int32_t p, bool outside) {
    if (outside) {
      for (int c = 0; c < channels; ++c) out[c][i] = fill_u8(border.fill);
      return;
    }
    const int32_t o = map.offsets()[p];
    pixel_fixed(planes, channels, map, k, q, mode, StaticMap::first_tap_x(o), StaticMap::first_tap_y(o),
                map.phases()[p], v);
    for (int c = 0; c < channels; ++c) out[c][i] = v[c];
  });
}

}  // namespace detail
}  // namespace engine
}  // namespace rt_resample
#endif  // RT_RESAMPLE_ENGINE_GATHER_SCALAR_ONCE

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/engine/gather.cpp"  // relative to rt_resample/
#include <hwy/foreach_target.h>                   // IWYU pragma: keep
#include <hwy/cache_control.h>
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace rt_resample {
namespace engine {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// A row's map data from pixel i0 on: offsets, phases and, when i0 lies on the grid of N-pixel
// chunks the tile records are kept for, the records of the chunk at i0 and after (else null).
// Returned by value so the kernels hold it in registers.
struct RowChunks {
  const int32_t* off;
  const uint16_t* ph;
  const uint8_t* tile_rows;
  const int32_t* tile_base;
};

HWY_INLINE RowChunks RowChunksOf(const StaticMap& map, int row, int i0, size_t N) {
  const std::size_t p0 = std::size_t(row) * std::size_t(map.width());
  RowChunks r{map.offsets() + p0, map.phases() + p0, nullptr, nullptr};
  if (map.tile_lanes() == int(N) && i0 % int(N) == 0) {
    const std::size_t c0 = std::size_t(row) * std::size_t(map.chunks_per_row()) + std::size_t(i0) / N;
    r.tile_rows = map.tile_rows() + c0;
    r.tile_base = map.tile_base() + c0;
  }
  return r;
}

// Keeps a vector the kernel reuses in a register. x86's two-table permute overwrites one of its
// tables, so for the W lookups of one window row GCC otherwise reloads the row from memory before
// each of them (measured: 6 loads per row instead of 2 for W = 3, which made the load ports the
// bottleneck of the RGB24 gather); an empty asm that "modifies" the vector forbids that.
template <class V>
HWY_INLINE void PinRegister(V& v) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_SSSE3 && (defined(__GNUC__) || defined(__clang__))  // x86 SIMD targets only
  asm("" : "+v"(v.raw));
#else
  (void)v;
#endif
}

// Copies of a partial last chunk's map data, padded with its first pixel (a safe offset).
struct ChunkTail {
  HWY_ALIGN int32_t off[detail::kMaxLanes];
  HWY_ALIGN uint16_t ph[detail::kMaxLanes];
};

// The chunk of output pixels [i, i + N) of a row (i < i1): points off/ph at their offsets and
// phases and returns how many of them lie before i1 (a partial last chunk points into `tail`).
// The kernels call it from a plain loop over chunks, not through a callback: Highway's vector
// stores may alias anything, so state captured by reference would be reloaded from memory after
// every store.
HWY_INLINE int ChunkAt(const RowChunks& rc, int i, int i1, int N, ChunkTail& tail, const int32_t*& off,
                       const uint16_t*& ph) {
  // The map streams from memory (6 bytes per pixel, read once per frame): fetch it well ahead,
  // the hardware prefetchers alone left the chunk waiting on its phases.
  hwy::Prefetch(rc.off + i + 512);
  hwy::Prefetch(rc.ph + i + 512);
  if (i + N <= i1) {
    off = rc.off + i;
    ph = rc.ph + i;
    return N;
  }
  const int n = i1 - i;
  for (int t = 0; t < N; ++t) {
    tail.off[t] = rc.off[t < n ? i + t : i];
    tail.ph[t] = rc.ph[t < n ? i + t : i];
  }
  off = tail.off;
  ph = tail.ph;
  return n;
}

// Lane i of the result is lane idx[i] of the 2N-lane table (lo, hi); 0 <= idx < 2N.
template <class D, class V>
HWY_INLINE V Lookup2(D d, V lo, V hi, hn::Vec<hn::RebindToSigned<D>> idx) {
#if HWY_TARGET == HWY_AVX3
  (void)d;
  if constexpr (std::is_same_v<hn::TFromD<D>, float>) {
    return V{_mm512_permutex2var_ps(lo.raw, idx.raw, hi.raw)};
  } else {
    return V{_mm512_permutex2var_epi32(lo.raw, idx.raw, hi.raw)};
  }
#else
  const hn::RebindToSigned<D> di;
  const auto n = hn::Set(di, int32_t(hn::Lanes(d)));
  const auto in_lo = hn::Lt(idx, n);
  const auto i = hn::IfThenElse(in_lo, idx, hn::Sub(idx, n));
  const auto a = hn::TableLookupLanes(lo, hn::IndicesFromVec(d, i));
  const auto b = hn::TableLookupLanes(hi, hn::IndicesFromVec(d, i));
  return hn::IfThenElse(hn::RebindMask(d, in_lo), a, b);
#endif
}

// Per-lane window coordinates of a tile chunk: offset - base = dy * S + dx, 0 <= dx < 2N; inv_s =
// 1 / S. In float, exactly: rel < 2^24, and (rel + 0.5) / S lies at least 0.5 / S away from an
// integer, far beyond float rounding.
template <class DI>
HWY_INLINE void TileCoords(DI di, hn::Vec<DI> rel, float s, float inv_s, hn::Vec<DI>& dx, hn::Vec<DI>& dy) {
  const hn::Rebind<float, DI> df;
  const auto relf = hn::ConvertTo(df, rel);
  const auto dyf = hn::Floor(hn::Mul(hn::Add(relf, hn::Set(df, 0.5f)), hn::Set(df, inv_s)));
  dy = hn::ConvertTo(di, dyf);
  dx = hn::ConvertTo(di, hn::NegMulAdd(dyf, hn::Set(df, s), relf));
}

// The vertical weight of window row rr for every lane: wy[rr - dy] when that tap exists, else 0.
template <class D>
HWY_INLINE hn::Vec<D> RowWeight(D d, const hn::TFromD<D>* wy, size_t N, int W, int rows, int rr,
                                hn::Vec<hn::RebindToSigned<D>> dy) {
  const hn::RebindToSigned<D> di;
  auto w = hn::Zero(d);
  for (int t = std::max(0, rr - rows + 1); t <= std::min(W - 1, rr); ++t)
    w = hn::IfThenElse(hn::RebindMask(d, hn::Eq(dy, hn::Set(di, rr - t))), hn::Load(d, wy + t * N), w);
  return w;
}

// The window of a tile chunk (map data at `off`) with any row count, the general case (the
// kernels take chunks of one to three first-tap rows through the unrolled cases below when W is
// known at compile time; fixed point with several channels only those of one row): its row count
// R = rows + W - 1, every lane's column dx in it, and per window row the lanes' vertical weights:
// wy itself for one first-tap row, else selected per lane (RowWeight) into wv. Returns where the
// row weights are.
template <class D>
HWY_INLINE const hn::TFromD<D>* TileWindow(D d, const RowChunks& rc, int chunk, const int32_t* off, size_t N,
                                           int W, float s, float inv_s, const hn::TFromD<D>* wy,
                                           hn::TFromD<D>* wv, int& R, hn::Vec<hn::RebindToSigned<D>>& dx) {
  const hn::RebindToSigned<D> di;
  const int rows = rc.tile_rows[chunk];
  R = rows + W - 1;
  const int32_t tb = rc.tile_base[chunk];
  hn::Vec<decltype(di)> dy;
  TileCoords(di, hn::Sub(hn::LoadU(di, off), hn::Set(di, tb)), s, inv_s, dx, dy);
  if (rows == 1) return wy;
  for (int rr = 0; rr < R; ++rr) hn::Store(RowWeight(d, wy, N, W, rows, rr, dy), d, wv + rr * N);
  return wv;
}

// A chunk of kRows = 2 or 3 first-tap rows (rel = offset - tile base = dy * S + dx): every lane's
// column dx, returned, and the kW + kRows - 1 window rows' weights, into wv. Integer only: dx < S
// (a column of the plane), so dy = #{k in 1..kRows-1 : rel >= k S}, no division; the row-weight
// selections have compile-time bounds and unroll.
template <int kW, int kRows, class D>
HWY_INLINE hn::Vec<hn::RebindToSigned<D>> FewRowWindow(D d, hn::Vec<hn::RebindToSigned<D>> rel, std::ptrdiff_t S,
                                                       const hn::TFromD<D>* wy, size_t N, hn::TFromD<D>* wv) {
  const hn::RebindToSigned<D> di;
  auto dx = rel, dy = hn::Zero(di);
  for (int k = 1; k < kRows; ++k) {
    const auto below = hn::Gt(rel, hn::Set(di, int32_t(k * S - 1)));  // rel >= k S
    dy = hn::Sub(dy, hn::VecFromMask(di, below));                    // mask lanes are -1
    dx = hn::IfThenElse(below, hn::Sub(rel, hn::Set(di, int32_t(k * S))), dx);
  }
  for (int rr = 0; rr < kW + kRows - 1; ++rr) hn::Store(RowWeight(d, wy, N, kW, kRows, rr, dy), d, wv + rr * N);
  return dx;
}

// One channel of a float tile chunk: sum over the R window rows (kR > 0: known at compile time,
// so the row loop unrolls; else R) of wrow[rr] * (sum over the W taps of wx[tx] * row[dx + tx]).
template <int kW, int kR, class D>
HWY_INLINE hn::Vec<D> TileSumF32(D d, const float* window, std::ptrdiff_t S, int W, int R, size_t N,
                                 hn::Vec<hn::RebindToSigned<D>> dx, const float* wx, const float* wrow) {
  const hn::RebindToSigned<D> di;
  if constexpr (kW > 0) W = kW;
  if constexpr (kR > 0) R = kR;
  // Two partial sums per row and two accumulators over rows: the multiply-add chains are the
  // critical path, halving their length lets consecutive taps overlap.
  auto acc0 = hn::Zero(d), acc1 = hn::Zero(d);
  // The next output row's window starts about one input row lower: fetch that row now.
  hwy::Prefetch(window + R * S);
  hwy::Prefetch(window + R * S + N);
  for (int rr = 0; rr < R; ++rr) {
    const float* src = window + rr * S;
    hwy::Prefetch(src + 16 * N);  // rows stream left to right: a few chunks ahead
    auto lo = hn::LoadU(d, src), hi = hn::LoadU(d, src + N);
    PinRegister(lo);
    PinRegister(hi);
    auto h0 = hn::Mul(hn::Load(d, wx), Lookup2(d, lo, hi, dx));
    auto h1 = hn::Zero(d);
    for (int tx = 1; tx < W; ++tx) {
      const auto t = Lookup2(d, lo, hi, hn::Add(dx, hn::Set(di, tx)));
      if (tx & 1) h1 = hn::MulAdd(hn::Load(d, wx + tx * N), t, h1);
      else h0 = hn::MulAdd(hn::Load(d, wx + tx * N), t, h0);
    }
    const auto h = hn::Add(h0, h1);
    if (rr & 1) acc1 = hn::MulAdd(hn::Load(d, wrow + rr * N), h, acc1);
    else acc0 = hn::MulAdd(hn::Load(d, wrow + rr * N), h, acc0);
  }
  return hn::Add(acc0, acc1);
}

// kW > 0: the kernel has kW taps and degree kW - 1 (every generated kernel but nearest), known at
// compile time so that the tap, Horner and window-row loops unroll and their trip counts never
// mispredict; kW == 0: any kernel, read at run time.
template <int kW>
void GatherRowF32T(const float* const* planes, int channels, const StaticMap& map,
                   const GatherKernel& k, BorderSpec border, int row, int i0, int i1, float* const* out) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const hn::Rebind<uint16_t, decltype(d)> du16;
  const size_t N = hn::Lanes(d);
  const int W = kW ? kW : k.support, deg = kW ? kW - 1 : k.degree;
  const std::ptrdiff_t S = map.layout().stride;
  HWY_ALIGN float wx[16 * detail::kMaxLanes];
  HWY_ALIGN float wy[16 * detail::kMaxLanes];
  HWY_ALIGN float tail[detail::kMaxLanes];
  HWY_ALIGN float wv[(StaticMap::kMaxTileRows + 16) * detail::kMaxLanes];
  const auto inv_phases = hn::Set(d, 1.0f / 256);
  const auto max_off = hn::Set(di, map.max_offset());
  const float Sf = float(S), inv_S = float(1.0 / double(S));
  const RowChunks rc = RowChunksOf(map, row, i0, N);
  ChunkTail chunk_tail;
  for (int i = i0, chunk = 0; i < i1; i += int(N), ++chunk) {
    const int32_t* off;
    const uint16_t* ph;
    const int n = ChunkAt(rc, i, i1, int(N), chunk_tail, off, ph);
    const auto p = hn::PromoteTo(di, hn::LoadU(du16, ph));
    const auto sx = hn::Mul(hn::ConvertTo(d, hn::And(p, hn::Set(di, 255))), inv_phases);
    const auto sy = hn::Mul(hn::ConvertTo(d, hn::ShiftRight<8>(p)), inv_phases);
    for (int t = 0; t < W; ++t) {
      const float* c = k.pieces.data() + (W - 1 - t) * (deg + 1);
      auto a = hn::Set(d, c[deg]);
      auto b = a;
      for (int e = deg - 1; e >= 0; --e) {
        a = hn::MulAdd(a, sx, hn::Set(d, c[e]));
        b = hn::MulAdd(b, sy, hn::Set(d, c[e]));
      }
      hn::Store(a, d, wx + t * N);
      hn::Store(b, d, wy + t * N);
    }
    if (rc.tile_rows && n == int(N) && rc.tile_rows[chunk]) {
      // Most chunks have one to three first-tap rows (undistortion: 58 % one, 42 % two; the 7
      // degree rotation: two or three): those take the unrolled cases, without TileCoords' float
      // division or RowWeight's run-time loops.
      const int rows = rc.tile_rows[chunk];
      const int32_t tb = rc.tile_base[chunk];
      if constexpr (kW > 0) {
        if (rows <= 3) {
          const auto rel = hn::Sub(hn::LoadU(di, off), hn::Set(di, tb));
          if (rows == 1) {  // dy = 0: dx = rel, the row weights are wy
            for (int c = 0; c < channels; ++c)
              hn::StoreU(TileSumF32<kW, kW>(d, planes[c] + tb, S, W, W, N, rel, wx, wy), d, out[c] + i);
          } else if (rows == 2) {
            const auto dx = FewRowWindow<kW, 2>(d, rel, S, wy, N, wv);
            for (int c = 0; c < channels; ++c)
              hn::StoreU(TileSumF32<kW, kW + 1>(d, planes[c] + tb, S, W, W + 1, N, dx, wx, wv), d, out[c] + i);
          } else {
            const auto dx = FewRowWindow<kW, 3>(d, rel, S, wy, N, wv);
            for (int c = 0; c < channels; ++c)
              hn::StoreU(TileSumF32<kW, kW + 2>(d, planes[c] + tb, S, W, W + 2, N, dx, wx, wv), d, out[c] + i);
          }
          continue;
        }
      }
      int R;
      hn::Vec<decltype(di)> dx;
      const float* wrow = TileWindow(d, rc, chunk, off, N, W, Sf, inv_S, wy, wv, R, dx);
      for (int c = 0; c < channels; ++c)
        hn::StoreU(TileSumF32<kW, 0>(d, planes[c] + tb, S, W, R, N, dx, wx, wrow), d, out[c] + i);  // tiles are whole vectors
      continue;
    }
    // Off the tile path: one gather per tap, from offsets clamped into the plane.
    const auto o = hn::Min(hn::Max(hn::LoadU(di, off), hn::Zero(di)), max_off);
    for (int c = 0; c < channels; ++c) {
      auto acc = hn::Zero(d);
      for (int ty = 0; ty < W; ++ty) {
        const float* base = planes[c] + ty * S;
        auto r = hn::Mul(hn::Load(d, wx), hn::GatherIndex(d, base, o));
        for (int tx = 1; tx < W; ++tx) r = hn::MulAdd(hn::Load(d, wx + tx * N), hn::GatherIndex(d, base + tx, o), r);
        acc = hn::MulAdd(hn::Load(d, wy + ty * N), r, acc);
      }
      if (n == int(N)) {
        hn::StoreU(acc, d, out[c] + i);
      } else {
        hn::Store(acc, d, tail);
        std::memcpy(out[c] + i, tail, sizeof(float) * std::size_t(n));
      }
    }
  }
  detail::exceptions_f32(planes, channels, map, k, border, row, i0, i1, out);
}

// Calls f(std::integral_constant<int, W>()) for the supports with a compiled kernel (W = 2..6:
// every generated kernel but nearest; 6 is the widest, sacht-quintic / bspline5 / omoms5), else
// f(std::integral_constant<int, 0>()), the kernel that reads W at run time.
template <class F>
HWY_INLINE void WithSupport(int W, const F& f) {
  switch (W) {
    case 2: return f(std::integral_constant<int, 2>());
    case 3: return f(std::integral_constant<int, 3>());
    case 4: return f(std::integral_constant<int, 4>());
    case 5: return f(std::integral_constant<int, 5>());
    case 6: return f(std::integral_constant<int, 6>());
    default: return f(std::integral_constant<int, 0>());
  }
}

void GatherRowF32(const float* const* planes, int channels, const StaticMap& map,
                  const GatherKernel& k, BorderSpec border, int row, int i0, int i1, float* const* out) {
  // The compiled kernels also fix the degree (W - 1).
  WithSupport(k.degree == k.support - 1 ? k.support : 0, [&](auto w) {
    GatherRowF32T<decltype(w)::value>(planes, channels, map, k, border, row, i0, i1, out);
  });
}

// Pairwise int16 products summed into int32 lanes: acc + a.lo * b.lo + a.hi * b.hi, where each
// int32 lane of a and b holds two int16 (lo in the low half).
template <class D32, class V32>
HWY_INLINE V32 PairMulAdd(D32 d32, V32 a, V32 b, V32 acc) {
#if HWY_TARGET != HWY_SCALAR
  // Highway's pairwise product: ReorderWidenMulAccumulate leaves the products split over two sums
  // in a target's own way (x86: already paired, `pmaddwd`; NEON: the low and the high halves;
  // SVE: the even and the odd products), RearrangeToOddPlusEven adds them into the pairwise sums
  // in lane order (NEON: one `addp`). From zero, so that acc is not itself added pairwise.
  const hn::Repartition<int16_t, D32> d16;
  V32 odd = hn::Zero(d32);
  const V32 even = hn::ReorderWidenMulAccumulate(d32, hn::BitCast(d16, a), hn::BitCast(d16, b), hn::Zero(d32), odd);
  return hn::Add(acc, hn::RearrangeToOddPlusEven(even, odd));
#else
  (void)d32;
  const V32 alo = hn::ShiftRight<16>(hn::ShiftLeft<16>(a)), ahi = hn::ShiftRight<16>(a);
  const V32 blo = hn::ShiftRight<16>(hn::ShiftLeft<16>(b)), bhi = hn::ShiftRight<16>(b);
  return hn::Add(acc, hn::Add(hn::Mul(alo, blo), hn::Mul(ahi, bhi)));
#endif
}

int VectorLanes32() { return int(hn::Lanes(hn::ScalableTag<int32_t>())); }

// The W single weights of every lane's phase as int32, w[t * N + lane], from the table of packed
// pairs (GatherKernel::pair_q, ceil(W/2) entries per phase; idx = phase * ceil(W/2)): one gather
// per pair, split by sign-extending shifts. The same values as GatherKernel::single_q.
template <class D32>
HWY_INLINE void SplitPairs(D32 d32, const int32_t* pairs, hn::Vec<D32> idx, int W, size_t N, int32_t* w) {
  for (int kk = 0; 2 * kk < W; ++kk) {
    const auto v = hn::GatherIndex(d32, pairs + kk, idx);
    hn::Store(hn::ShiftRight<16>(hn::ShiftLeft<16>(v)), d32, w + 2 * kk * N);
    if (2 * kk + 1 < W) hn::Store(hn::ShiftRight<16>(v), d32, w + (2 * kk + 1) * N);
  }
}

// A fixed-point column sum (Q(coeff + sb)) rounded to an integer and saturated to 8 bits.
template <class D32>
HWY_INLINE hn::Vec<hn::Rebind<uint8_t, D32>> RoundedU8(D32 d32, hn::Vec<D32> acc, int out_shift) {
  const auto v = hn::ShiftRightSame(hn::Add(acc, hn::Set(d32, 1 << (out_shift - 1))), out_shift);
  return hn::DemoteTo(hn::Rebind<uint8_t, D32>(), hn::Min(hn::Max(v, hn::Zero(d32)), hn::Set(d32, 255)));
}

// The output pixels [i, i + N) of every channel from a fixed-point tile chunk at window element
// tb: per channel, the sum over the R window rows (kR > 0: known at compile time, so the row loop
// unrolls; else R) of wrow[rr] * round(sum over the K tap pairs of the pairwise products, >> sb),
// rounded by out_shift and clamped to 8 bits. dx: every lane's column in the window.
template <int kW, int kR, class D32>
HWY_INLINE void TileChannelsFixed(D32 d32, const int16_t* const* planes, int channels, std::ptrdiff_t S, int32_t tb,
                                  int K, int R, size_t N, int sb, int out_shift, hn::Vec<D32> dx,
                                  const int32_t* wx, const int32_t* wrow, uint8_t* const* out, int i) {
  const hn::Repartition<int16_t, D32> d16;
  const hn::Rebind<uint8_t, D32> du8;
  if constexpr (kW > 0) K = (kW + 1) / 2;
  if constexpr (kR > 0) R = kR;
  const auto row_round = hn::Set(d32, 1 << (sb - 1));
  // The pair (src[dx + 2kk], src[dx + 2kk + 1]) is lane dx / 2 of the view at src + 2kk (even dx)
  // or of the one at src + 2kk + 1 (odd dx): see the caller.
  const auto pair_idx = hn::Add(hn::ShiftRight<1>(dx), hn::Mul(hn::And(dx, hn::Set(d32, 1)), hn::Set(d32, int32_t(N))));
  for (int c = 0; c < channels; ++c) {
    auto acc = hn::Zero(d32);
    for (int rr = 0; rr < R; ++rr) {
      const int16_t* src = planes[c] + tb + rr * S;
      hwy::Prefetch(src + 4 * N);
      auto h = hn::Zero(d32);
      for (int kk = 0; kk < K; ++kk) {
        const auto even = hn::BitCast(d32, hn::LoadU(d16, src + 2 * kk));
        const auto odd = hn::BitCast(d32, hn::LoadU(d16, src + 2 * kk + 1));
        h = PairMulAdd(d32, Lookup2(d32, even, odd, pair_idx), hn::Load(d32, wx + kk * N), h);
      }
      h = hn::ShiftRightSame(hn::Add(h, row_round), sb);
      acc = hn::Add(acc, hn::Mul(h, hn::Load(d32, wrow + rr * N)));
    }
    hn::StoreU(RoundedU8(d32, acc, out_shift), du8, out[c] + i);
  }
}

// kW > 0: the kernel has kW taps (known at compile time, as for GatherRowF32T; the degree does not
// matter here, the weights come from tables); kW == 0: any support, read at run time.
//
// No int32 intermediate can overflow. Let L = max over phases of sum_t |weights_q[p][t]| / 2^sb
// (the l1 norm of a phase's weights; 1 for the B-splines, whose weights are positive; it grows with
// W only through the negative lobes). A coefficient is |c| <= 32767 (int16; coeff_bits keeps
// coeff_bound * 2^coeff_bits below that). Row sum: |h| <= 32767 * L * 2^sb (plus the 2^(sb-1)
// rounding), rounded to |h'| <= 32767 * L. Column sum: |acc| <= 32767 * L^2 * 2^sb, plus the
// rounding 2^(out_shift-1) <= 2^20 (coeff_bound >= 255 gives coeff_bits <= 7). With sb = 14 that is
// below 2^31 for L < 2 (32767 * 4 * 2^14 + 2^20 < 2^31), whatever W is: the taps enter only through
// L (scale_bits < 14 only lowers the bounds). The pairwise multiply-add (_mm_madd_epi16) adds
// partial row sums, within the same bound.
// The test "fixed-point gather: every kernel's weights keep the int32 sums in range" checks L < 2
// for every kernel of the table (today: 1 for the B-splines, OMOMS and sacht-*, W = 6 included;
// 1.25 at most, keys and schaum3).
template <int kW>
void GatherRowFixedT(const int16_t* const* planes, int channels, const StaticMap& map,
                     const GatherKernel& k, const FixedFormat& q, BorderSpec border, int row,
                     int i0, int i1, uint8_t* const* out) {
  const hn::ScalableTag<int32_t> d32;
  const hn::Rebind<uint16_t, decltype(d32)> du16;
  const hn::Rebind<uint8_t, decltype(d32)> du8;
  const size_t N = hn::Lanes(d32);
  const int W = kW ? kW : k.support, K = (W + 1) / 2, sb = k.scale_bits;
  const int out_shift = q.coeff_bits + sb;
  const std::ptrdiff_t S = map.layout().stride;
  HWY_ALIGN int32_t wx[8 * detail::kMaxLanes];
  HWY_ALIGN int32_t wy[16 * detail::kMaxLanes];
  HWY_ALIGN uint8_t tail[detail::kMaxLanes];
  const auto row_round = hn::Set(d32, 1 << (sb - 1));
  const auto zero = hn::Zero(d32);
  const auto max_off = hn::Set(d32, map.max_offset());
#if HWY_TARGET != HWY_SCALAR
  HWY_ALIGN int32_t wv[(StaticMap::kMaxTileRows + 16) * detail::kMaxLanes];
  const float Sf = float(S), inv_S = float(1.0 / double(S));
#endif
  const RowChunks rc = RowChunksOf(map, row, i0, N);
  ChunkTail chunk_tail;
  for (int i = i0, chunk = 0; i < i1; i += int(N), ++chunk) {
    const int32_t* off;
    const uint16_t* ph;
    const int n = ChunkAt(rc, i, i1, int(N), chunk_tail, off, ph);
    const auto p = hn::BitCast(d32, hn::PromoteTo(hn::RebindToUnsigned<decltype(d32)>(), hn::LoadU(du16, ph)));
    const auto px = hn::And(p, hn::Set(d32, 255));
    const auto py = hn::ShiftRight<8>(p);
    const auto pxK = hn::Mul(px, hn::Set(d32, K));
    // The weights of a phase come two at a time from the table of packed pairs: one 32-bit gather
    // per pair of taps instead of one per tap (hardware gathers were most of what the fixed path
    // spent beyond the float one, which computes its weights by Horner).
    SplitPairs(d32, k.pair_q.data(), hn::Mul(py, hn::Set(d32, K)), W, N, wy);
    // Horizontal weights as packed pairs (taps 2kk, 2kk + 1; for odd W the last pair's second
    // weight is 0), the operand of the pairwise multiply-add on both paths.
    for (int kk = 0; kk < K; ++kk) hn::Store(hn::GatherIndex(d32, k.pair_q.data() + kk, pxK), d32, wx + kk * N);
#if HWY_TARGET != HWY_SCALAR  // (tiles need two lanes or more: StaticMap::plan_tiles)
    if (rc.tile_rows && n == int(N) && rc.tile_rows[chunk]) {
      // Gather-free, two taps per lookup: the window row read as int32 lanes holds pairs of
      // adjacent int16 coefficients, (s[2j], s[2j + 1]) from s = src and (s[2j + 1], s[2j + 2])
      // from s = src + 1, so the pair (src[dx + 2kk], src[dx + 2kk + 1]) of every lane is lane
      // dx / 2 of the view read at src + 2kk (even dx) or src + 2kk + 1 (odd dx): one two-table
      // lookup with the same index for every pair and row, then one int16 x int16 pairwise
      // multiply-add. Half the lookups of one per tap and no widening of the window to int32
      // (exactly the same integer sums: the products are summed in int32 either way). The loads
      // reach at most W - 1 samples past the 2N of a window row, within the stride's slack
      // (plane_layout_for). Tiles hold dx + W - 1 < 2N, so dx / 2 < N.
      const int rows = rc.tile_rows[chunk];
      const int32_t tb = rc.tile_base[chunk];
      // As in the float kernel: one to three first-tap rows unrolled, more through TileWindow.
      // With several channels only chunks of one row: on AVX3 the unrolled two- and three-row
      // cases made the RGB24 gather 1.2-1.5x slower (a stall on a window-row load in the profile,
      // cause not found; bench/README.md), where one row is 2-14 % faster (undistortion). Two channels (the
      // chroma of NV12 and YUYV) follow the measured three-channel case.
      if constexpr (kW > 0) {
        if (rows <= (channels == 1 ? 3 : 1)) {
          const auto rel = hn::Sub(hn::LoadU(d32, off), hn::Set(d32, tb));
          if (rows == 1)
            TileChannelsFixed<kW, kW>(d32, planes, channels, S, tb, K, W, N, sb, out_shift, rel, wx, wy, out, i);
          else if (rows == 2)
            TileChannelsFixed<kW, kW + 1>(d32, planes, channels, S, tb, K, W + 1, N, sb, out_shift,
                                          FewRowWindow<kW, 2>(d32, rel, S, wy, N, wv), wx, wv, out, i);
          else
            TileChannelsFixed<kW, kW + 2>(d32, planes, channels, S, tb, K, W + 2, N, sb, out_shift,
                                          FewRowWindow<kW, 3>(d32, rel, S, wy, N, wv), wx, wv, out, i);
          continue;
        }
      }
      int R;
      hn::Vec<decltype(d32)> dx;
      const int32_t* wrow = TileWindow(d32, rc, chunk, off, N, W, Sf, inv_S, wy, wv, R, dx);
      TileChannelsFixed<kW, 0>(d32, planes, channels, S, tb, K, R, N, sb, out_shift, dx, wx, wrow, out, i);
      continue;
    }
#endif
    const auto o = hn::Min(hn::Max(hn::LoadU(d32, off), zero), max_off);  // clamped into the plane
    const auto ob = hn::ShiftLeft<1>(o);  // byte offsets of the first taps
    for (int c = 0; c < channels; ++c) {
      const int32_t* base = reinterpret_cast<const int32_t*>(planes[c]);
      auto acc = zero;
      for (int ty = 0; ty < W; ++ty) {
        auto h = zero;
        for (int kk = 0; kk < K; ++kk) {
          const auto byte_off = hn::Add(ob, hn::Set(d32, int32_t(2 * (ty * S + 2 * kk))));
          h = PairMulAdd(d32, hn::GatherOffset(d32, base, byte_off), hn::Load(d32, wx + kk * N), h);
        }
        h = hn::ShiftRightSame(hn::Add(h, row_round), sb);
        acc = hn::Add(acc, hn::Mul(h, hn::Load(d32, wy + ty * N)));
      }
      const auto b = RoundedU8(d32, acc, out_shift);
      if (n == int(N)) {
        hn::StoreU(b, du8, out[c] + i);
      } else {
        hn::Store(b, du8, tail);
        std::memcpy(out[c] + i, tail, std::size_t(n));
      }
    }
  }
  detail::exceptions_fixed(planes, channels, map, k, q, border, row, i0, i1, out);
}

void GatherRowFixed(const int16_t* const* planes, int channels, const StaticMap& map,
                    const GatherKernel& k, const FixedFormat& q, BorderSpec border, int row,
                    int i0, int i1, uint8_t* const* out) {
  WithSupport(k.support, [&](auto w) {
    GatherRowFixedT<decltype(w)::value>(planes, channels, map, k, q, border, row, i0, i1, out);
  });
}

}  // namespace HWY_NAMESPACE
}  // namespace engine
}  // namespace rt_resample
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace rt_resample {
namespace engine {

HWY_EXPORT(GatherRowF32);
HWY_EXPORT(VectorLanes32);
HWY_EXPORT(GatherRowFixed);

namespace {
void check(const StaticMap& map, const GatherKernel& k, int channels, int row) {
  if (map.support() != k.support) throw std::invalid_argument("gather: map and kernel support differ");
  if (channels < 1 || channels > 8) throw std::invalid_argument("gather: 1..8 channels");
  if (row < 0 || row >= map.height()) throw std::invalid_argument("gather: row outside the map");
}
}  // namespace

int vector_lanes32() { return HWY_DYNAMIC_DISPATCH(VectorLanes32)(); }

void gather_row_f32(const float* const* planes, int channels, const StaticMap& map,
                    const GatherKernel& kernel, BorderSpec border, int row, float* const* out) {
  gather_row_f32(planes, channels, map, kernel, border, row, 0, map.width(), out);
}

void gather_row_f32(const float* const* planes, int channels, const StaticMap& map,
                    const GatherKernel& kernel, BorderSpec border, int row, int i0, int i1,
                    float* const* out) {
  check(map, kernel, channels, row);
  if (i0 < 0 || i1 > map.width() || i0 > i1) throw std::invalid_argument("gather: column range outside the map");
  HWY_DYNAMIC_DISPATCH(GatherRowF32)(planes, channels, map, kernel, border, row, i0, i1, out);
}

void gather_row_fixed(const int16_t* const* planes, int channels, const StaticMap& map,
                      const GatherKernel& kernel, const FixedFormat& q, BorderSpec border,
                      int row, uint8_t* const* out) {
  gather_row_fixed(planes, channels, map, kernel, q, border, row, 0, map.width(), out);
}

void gather_row_fixed(const int16_t* const* planes, int channels, const StaticMap& map,
                      const GatherKernel& kernel, const FixedFormat& q, BorderSpec border,
                      int row, int i0, int i1, uint8_t* const* out) {
  check(map, kernel, channels, row);
  if (i0 < 0 || i1 > map.width() || i0 > i1) throw std::invalid_argument("gather: column range outside the map");
  HWY_DYNAMIC_DISPATCH(GatherRowFixed)(planes, channels, map, kernel, q, border, row, i0, i1, out);
}

namespace reference {

void gather_row_f32(const float* const* planes, int channels, const StaticMap& map,
                    const GatherKernel& kernel, BorderSpec border, int row, float* const* out) {
  check(map, kernel, channels, row);
  float v[8];
  for (int i = 0; i < map.width(); ++i) {
    const std::size_t p = std::size_t(row) * map.width() + i;
    const int32_t o = map.offsets()[p];
    detail::pixel_f32(planes, channels, map, kernel, border.mode, detail::first_tap_x(map, o),
                      detail::first_tap_y(map, o), map.phases()[p], v);
    for (int c = 0; c < channels; ++c) out[c][i] = v[c];
  }
  detail::exceptions_f32(planes, channels, map, kernel, border, row, 0, map.width(), out);
}

void gather_row_fixed(const int16_t* const* planes, int channels, const StaticMap& map,
                      const GatherKernel& kernel, const FixedFormat& q, BorderSpec border,
                      int row, uint8_t* const* out) {
  check(map, kernel, channels, row);
  uint8_t v[8];
  for (int i = 0; i < map.width(); ++i) {
    const std::size_t p = std::size_t(row) * map.width() + i;
    const int32_t o = map.offsets()[p];
    detail::pixel_fixed(planes, channels, map, kernel, q, border.mode, detail::first_tap_x(map, o),
                        detail::first_tap_y(map, o), map.phases()[p], v);
    for (int c = 0; c < channels; ++c) out[c][i] = v[c];
  }
  detail::exceptions_fixed(planes, channels, map, kernel, q, border, row, 0, map.width(), out);
}

}  // namespace reference
}  // namespace engine
}  // namespace rt_resample
#endif  // HWY_ONCE
