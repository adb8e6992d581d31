// The prefilter c = q * f of one channel into a padded plane (stages.h), float32 and fixed point.
//
// Rows: a band of N rows (N = the vector's lane count) is transposed into scratch so that one
// vector holds sample x of all N rows; the FIR, the forward and the backward recursion then run
// along x with every lane an independent row (the "many rows at once" form of the horizontal
// recursion). Columns: vectors run along the row, the recursions step over rows, in strips of
// columns so a strip's rows stay in cache between the forward and the backward pass.
#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "rt_resample/engine/stages.h"
#include "src/engine/plane_util.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/engine/prefilter.cpp"  // relative to rt_resample/
#include <hwy/foreach_target.h>                      // IWYU pragma: keep
#include <hwy/cache_control.h>
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace rt_resample {
namespace engine {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Arithmetic policies: float (fused multiply-add) and Q15 fixed point (detail::mul_q15 lane-wise).
struct FloatArith {
  using T = float;
  using D = hn::ScalableTag<float>;
  using V = hn::Vec<D>;
  static const float* lower(const LinePlan& p) { return p.lower_f.data(); }
  static const float* upper(const LinePlan& p) { return p.upper_f.data(); }
  static const float* inv_diag(const LinePlan& p) { return p.inv_diag_f.data(); }
  static const float* fir(const LinePlan& p) { return p.fir_f.data(); }
  static HWY_INLINE V Mul(D d, T c, V v) { return hn::Mul(hn::Set(d, c), v); }
  static HWY_INLINE V MulAdd(D d, T c, V v, V acc) { return hn::MulAdd(hn::Set(d, c), v, acc); }
  static HWY_INLINE V NegMulAdd(D d, T c, V v, V acc) { return hn::NegMulAdd(hn::Set(d, c), v, acc); }
};

struct FixedArith {
  using T = int32_t;
  using D = hn::ScalableTag<int32_t>;
  using V = hn::Vec<D>;
  static const int32_t* lower(const LinePlan& p) { return p.lower_q.data(); }
  static const int32_t* upper(const LinePlan& p) { return p.upper_q.data(); }
  static const int32_t* inv_diag(const LinePlan& p) { return p.inv_diag_q.data(); }
  static const int32_t* fir(const LinePlan& p) { return p.fir_q.data(); }
  static HWY_INLINE V Mul(D d, T c, V v) {
    const V cv = hn::Set(d, c);
    const V vh = hn::ShiftRight<14>(v);
    const V vl = hn::And(v, hn::Set(d, 0x3FFF));
    const V t = hn::Add(hn::Mul(vl, cv), hn::Set(d, 1 << 14));
    return hn::ShiftRight<1>(hn::Add(hn::Mul(vh, cv), hn::ShiftRight<14>(t)));
  }
  static HWY_INLINE V MulAdd(D d, T c, V v, V acc) { return hn::Add(acc, Mul(d, c, v)); }
  static HWY_INLINE V NegMulAdd(D d, T c, V v, V acc) { return hn::Sub(acc, Mul(d, c, v)); }
};

// The three line operations on `count` vectors at p, p + step, ... (step in elements).
template <class A>
HWY_INLINE void LineFir(typename A::D d, const LinePlan& plan, const typename A::T* src,
                        std::ptrdiff_t src_step, typename A::T* dst, std::ptrdiff_t dst_step,
                        int count, std::ptrdiff_t lane_count) {
  // dst[i] = sum_j fir[r + j] src[extend(i + j)]; lane_count: vectors per position (1 for rows).
  const int r = int(plan.fir.size()) / 2;
  const typename A::T* f = A::fir(plan);
  const size_t N = hn::Lanes(d);
  // extend_index (an out-of-line call) only within r of the ends: calling it per tap and position
  // made a width-5 FIR cost more than the IFIR (the -stable kernels' FIR part, 2x the frame time).
  // The same sums in the same order everywhere, so the output does not change.
  auto position = [&](int i, bool edge) {
    for (std::ptrdiff_t k = 0; k < lane_count; ++k) {
      auto acc = hn::Zero(d);
      for (int j = -r; j <= r; ++j) {
        const long s = edge ? extend_index(i + j, count, plan.mode) : long(i + j);
        acc = A::MulAdd(d, f[r + j], hn::LoadU(d, src + s * src_step + k * std::ptrdiff_t(N)), acc);
      }
      hn::StoreU(acc, d, dst + i * dst_step + k * std::ptrdiff_t(N));
    }
  };
  const int lo = std::min(r, count), hi = std::max(lo, count - r);
  for (int i = 0; i < lo; ++i) position(i, true);
  for (int i = lo; i < hi; ++i) position(i, false);
  for (int i = hi; i < count; ++i) position(i, true);
}

template <class A>
HWY_INLINE void LineForward(typename A::D d, const LinePlan& plan, typename A::T* p,
                            std::ptrdiff_t step) {
  const int m = plan.m, n = plan.n;
  const typename A::T* L = A::lower(plan);
  if (m == 2 && n >= 2) {
    // Common case (5-tap IFIR): the two previous values stay in registers.
    auto y2 = hn::LoadU(d, p);
    auto y1 = A::NegMulAdd(d, L[1 * 2 + 0], y2, hn::LoadU(d, p + step));
    hn::StoreU(y1, d, p + step);
    for (int i = 2; i < n; ++i) {
      typename A::T* q = p + i * step;
      auto y = A::NegMulAdd(d, L[i * 2 + 0], y1, A::NegMulAdd(d, L[i * 2 + 1], y2, hn::LoadU(d, q)));
      hn::StoreU(y, d, q);
      y2 = y1;
      y1 = y;
    }
    return;
  }
  for (int i = 1; i < n; ++i) {
    typename A::T* q = p + i * step;
    auto y = hn::LoadU(d, q);
    for (int l = 1; l <= m && l <= i; ++l) y = A::NegMulAdd(d, L[i * m + l - 1], hn::LoadU(d, q - l * step), y);
    hn::StoreU(y, d, q);
  }
}

template <class A>
HWY_INLINE void LineBackward(typename A::D d, const LinePlan& plan, typename A::T* p,
                             std::ptrdiff_t step) {
  const int m = plan.m, n = plan.n;
  const typename A::T* U = A::upper(plan);
  const typename A::T* G = A::inv_diag(plan);
  if (m == 2 && n >= 2) {
    typename A::T* q = p + (n - 1) * step;
    auto c2 = A::Mul(d, G[n - 1], hn::LoadU(d, q));
    hn::StoreU(c2, d, q);
    q -= step;
    auto c1 = A::NegMulAdd(d, U[(n - 2) * 2 + 0], c2, A::Mul(d, G[n - 2], hn::LoadU(d, q)));
    hn::StoreU(c1, d, q);
    for (int i = n - 3; i >= 0; --i) {
      q = p + i * step;
      auto c = A::NegMulAdd(d, U[i * 2 + 1], c2, A::NegMulAdd(d, U[i * 2 + 0], c1, A::Mul(d, G[i], hn::LoadU(d, q))));
      // Same order as the generic loop: l = 1 first, then l = 2.
      hn::StoreU(c, d, q);
      c2 = c1;
      c1 = c;
    }
    return;
  }
  for (int i = n - 1; i >= 0; --i) {
    typename A::T* q = p + i * step;
    auto c = A::Mul(d, G[i], hn::LoadU(d, q));
    for (int l = 1; l <= m && i + l < n; ++l) c = A::NegMulAdd(d, U[i * m + l - 1], hn::LoadU(d, q + l * step), c);
    hn::StoreU(c, d, q);
  }
}

// LineForward / LineBackward on four independent bands at once (the common 5-tap IFIR): each
// band's recursion is one dependent step per sample, so independent bands in flight hide its
// latency. Measured against two bands: fixed point 8 % faster (its exact Q15 product is a chain
// of six integer operations), float unchanged. The steps are LineForward's and LineBackward's,
// in their order, so the values are the same.
template <class A>
HWY_INLINE void LineForward4(typename A::D d, const LinePlan& plan, typename A::T* a, typename A::T* b,
                             typename A::T* c, typename A::T* e, std::ptrdiff_t step) {
  const int n = plan.n;
  const typename A::T* L = A::lower(plan);
  auto a2 = hn::LoadU(d, a), b2 = hn::LoadU(d, b), c2 = hn::LoadU(d, c), e2 = hn::LoadU(d, e);
  auto a1 = A::NegMulAdd(d, L[2], a2, hn::LoadU(d, a + step));
  auto b1 = A::NegMulAdd(d, L[2], b2, hn::LoadU(d, b + step));
  auto c1 = A::NegMulAdd(d, L[2], c2, hn::LoadU(d, c + step));
  auto e1 = A::NegMulAdd(d, L[2], e2, hn::LoadU(d, e + step));
  hn::StoreU(a1, d, a + step);
  hn::StoreU(b1, d, b + step);
  hn::StoreU(c1, d, c + step);
  hn::StoreU(e1, d, e + step);
  for (int i = 2; i < n; ++i) {
    const std::ptrdiff_t o = i * step;
    const typename A::T l0 = L[i * 2 + 0], l1 = L[i * 2 + 1];
    const auto ya = A::NegMulAdd(d, l0, a1, A::NegMulAdd(d, l1, a2, hn::LoadU(d, a + o)));
    const auto yb = A::NegMulAdd(d, l0, b1, A::NegMulAdd(d, l1, b2, hn::LoadU(d, b + o)));
    const auto yc = A::NegMulAdd(d, l0, c1, A::NegMulAdd(d, l1, c2, hn::LoadU(d, c + o)));
    const auto ye = A::NegMulAdd(d, l0, e1, A::NegMulAdd(d, l1, e2, hn::LoadU(d, e + o)));
    hn::StoreU(ya, d, a + o);
    hn::StoreU(yb, d, b + o);
    hn::StoreU(yc, d, c + o);
    hn::StoreU(ye, d, e + o);
    a2 = a1, a1 = ya, b2 = b1, b1 = yb, c2 = c1, c1 = yc, e2 = e1, e1 = ye;
  }
}

template <class A>
HWY_INLINE void LineBackward4(typename A::D d, const LinePlan& plan, typename A::T* a, typename A::T* b,
                              typename A::T* c, typename A::T* e, std::ptrdiff_t step) {
  const int n = plan.n;
  const typename A::T* U = A::upper(plan);
  const typename A::T* G = A::inv_diag(plan);
  std::ptrdiff_t o = (n - 1) * step;
  const typename A::T g = G[n - 1];
  auto a2 = A::Mul(d, g, hn::LoadU(d, a + o)), b2 = A::Mul(d, g, hn::LoadU(d, b + o));
  auto c2 = A::Mul(d, g, hn::LoadU(d, c + o)), e2 = A::Mul(d, g, hn::LoadU(d, e + o));
  hn::StoreU(a2, d, a + o);
  hn::StoreU(b2, d, b + o);
  hn::StoreU(c2, d, c + o);
  hn::StoreU(e2, d, e + o);
  o -= step;
  const typename A::T u = U[(n - 2) * 2], g1 = G[n - 2];
  auto a1 = A::NegMulAdd(d, u, a2, A::Mul(d, g1, hn::LoadU(d, a + o)));
  auto b1 = A::NegMulAdd(d, u, b2, A::Mul(d, g1, hn::LoadU(d, b + o)));
  auto c1 = A::NegMulAdd(d, u, c2, A::Mul(d, g1, hn::LoadU(d, c + o)));
  auto e1 = A::NegMulAdd(d, u, e2, A::Mul(d, g1, hn::LoadU(d, e + o)));
  hn::StoreU(a1, d, a + o);
  hn::StoreU(b1, d, b + o);
  hn::StoreU(c1, d, c + o);
  hn::StoreU(e1, d, e + o);
  for (int i = n - 3; i >= 0; --i) {
    o = i * step;
    const typename A::T u0 = U[i * 2 + 0], u1 = U[i * 2 + 1], gi = G[i];
    const auto ca = A::NegMulAdd(d, u1, a2, A::NegMulAdd(d, u0, a1, A::Mul(d, gi, hn::LoadU(d, a + o))));
    const auto cb = A::NegMulAdd(d, u1, b2, A::NegMulAdd(d, u0, b1, A::Mul(d, gi, hn::LoadU(d, b + o))));
    const auto cc = A::NegMulAdd(d, u1, c2, A::NegMulAdd(d, u0, c1, A::Mul(d, gi, hn::LoadU(d, c + o))));
    const auto ce = A::NegMulAdd(d, u1, e2, A::NegMulAdd(d, u0, e1, A::Mul(d, gi, hn::LoadU(d, e + o))));
    hn::StoreU(ca, d, a + o);
    hn::StoreU(cb, d, b + o);
    hn::StoreU(cc, d, c + o);
    hn::StoreU(ce, d, e + o);
    a2 = a1, a1 = ca, b2 = b1, b1 = cb, c2 = c1, c1 = cc, e2 = e1, e1 = ce;
  }
}

// In-register transpose of N vectors of N lanes (sized targets): log2(N) rounds of the perfect
// unshuffle (ConcatEven / ConcatOdd of row pairs), each of which rotates the element index's bits
// by one; after log2(N) rounds row and column bits have swapped.
#if !HWY_HAVE_SCALABLE && HWY_TARGET != HWY_SCALAR
template <class D>
HWY_INLINE void TransposeSquare(D d, hn::Vec<D>* v) {
  constexpr size_t N = hn::MaxLanes(D());
#if HWY_TARGET == HWY_AVX3
  if constexpr (N == 16 && sizeof(hn::TFromD<D>) == 4) {
    // AVX-512, 16 x 16 32-bit lanes: the in-block unpacks (cheap, single-cycle) do the first two
    // rounds, two rounds of 128-bit block shuffles the rest: 64 shuffles as before, but half of
    // them in-block instead of all two-table permutes.
    const hn::Repartition<uint64_t, D> d64;
    hn::Vec<D> t[16];
    for (int i = 0; i < 16; i += 2) {
      t[i] = hn::InterleaveLower(d, v[i], v[i + 1]);      // rows i, i+1: lanes 0 1 of each block
      t[i + 1] = hn::InterleaveUpper(d, v[i], v[i + 1]);  // lanes 2 3
    }
    for (int i = 0; i < 16; i += 4) {
      for (int k = 0; k < 2; ++k) {
        const auto a = hn::BitCast(d64, t[i + k]), b = hn::BitCast(d64, t[i + 2 + k]);
        v[i + 2 * k] = hn::BitCast(d, hn::InterleaveLower(d64, a, b));
        v[i + 2 * k + 1] = hn::BitCast(d, hn::InterleaveUpper(d64, a, b));
      }
    }
    // Now v[4q + j] holds, in block b, row 4q..4q+3's element 4b + j. Gather the blocks.
    // Blocks 0 and 2 of a then of b (sel 0), or blocks 1 and 3 (sel 1).
    const hn::Repartition<int32_t, D> di;
    const auto blocks = [di](hn::Vec<D> a, hn::Vec<D> b, int sel) {
      const __m512i ai = hn::BitCast(di, a).raw, bi = hn::BitCast(di, b).raw;
      const __m512i r = sel ? _mm512_shuffle_i32x4(ai, bi, 0xDD) : _mm512_shuffle_i32x4(ai, bi, 0x88);
      return hn::BitCast(D(), hn::Vec<decltype(di)>{r});
    };
    for (int j = 0; j < 4; ++j) {
      t[j] = blocks(v[j], v[4 + j], 0);        // blocks 0, 2 of rows 0-3 and 4-7
      t[4 + j] = blocks(v[j], v[4 + j], 1);    // blocks 1, 3
      t[8 + j] = blocks(v[8 + j], v[12 + j], 0);
      t[12 + j] = blocks(v[8 + j], v[12 + j], 1);
    }
    for (int j = 0; j < 4; ++j) {
      v[j] = blocks(t[j], t[8 + j], 0);          // column j
      v[4 + j] = blocks(t[4 + j], t[12 + j], 0);  // column 4 + j
      v[8 + j] = blocks(t[j], t[8 + j], 1);       // column 8 + j
      v[12 + j] = blocks(t[4 + j], t[12 + j], 1); // column 12 + j
    }
    return;
  }
#endif
  hn::Vec<D> t[N];
  for (size_t round = 1; round < N; round *= 2) {
    for (size_t o = 0; o < N / 2; ++o) {
      t[o] = hn::ConcatEven(d, v[2 * o + 1], v[2 * o]);
      t[N / 2 + o] = hn::ConcatOdd(d, v[2 * o + 1], v[2 * o]);
    }
    for (size_t o = 0; o < N; ++o) v[o] = t[o];
  }
}
#endif

// TransposeLoadBand (below) for float32 samples (bytes == 4, float path only): the same blocks,
// loaded as they are. A function of its own so the 8/16-bit one stays as it was.
template <class A>
HWY_INLINE int TransposeLoadBandF32(typename A::D d, const ChannelSource& in, int y0, int nr, int w,
                                    typename A::T* band) {
#if !HWY_HAVE_SCALABLE && HWY_TARGET != HWY_SCALAR
  constexpr size_t N = hn::MaxLanes(typename A::D());
  if constexpr (!std::is_same_v<typename A::T, float>) {
    (void)d, (void)in, (void)y0, (void)nr, (void)w, (void)band;
    return 0;
  } else {
    if (N < 2 || in.step != 4) return 0;
    const float* rows[N];
    for (size_t l = 0; l < N; ++l)
      rows[l] = int(l) < nr ? reinterpret_cast<const float*>(in.base + std::ptrdiff_t(y0 + int(l)) * in.row_stride)
                            : nullptr;
    hn::Vec<typename A::D> v[N];
    int x0 = 0;
    for (; x0 + int(N) <= w; x0 += int(N)) {
      for (size_t l = 0; l < N; ++l) {
        if (!rows[l]) {
          v[l] = hn::Zero(d);
          continue;
        }
        hwy::Prefetch(rows[l] + x0 + 8 * int(N));
        v[l] = hn::LoadU(d, rows[l] + x0);
      }
      TransposeSquare(d, v);
      for (size_t j = 0; j < N; ++j) hn::StoreU(v[j], d, band + (std::size_t(x0) + j) * N);
    }
    return x0;
  }
#else
  (void)d, (void)in, (void)y0, (void)nr, (void)w, (void)band;
  return 0;
#endif
}

// Band rows y0..y0+nr-1 of a planar (step 1) source into transposed scratch, N x N blocks at a
// time; returns the first column left to the caller (all of them when blocks do not apply).
template <class A>
HWY_INLINE int TransposeLoadBand(typename A::D d, const ChannelSource& in, int y0, int nr, int w,
                                 int shift, typename A::T* band) {
#if !HWY_HAVE_SCALABLE && HWY_TARGET != HWY_SCALAR
  constexpr size_t N = hn::MaxLanes(typename A::D());
  if (N < 2 || in.step != in.bytes) return 0;
  const hn::RebindToSigned<typename A::D> di;
  const hn::Rebind<uint8_t, decltype(di)> du8;
  const hn::Rebind<uint16_t, decltype(di)> du16;
  const hn::RebindToUnsigned<decltype(di)> du32;
  // The band's row pointers and the sample size, read once (not through `in` after every store).
  const uint8_t* rows[N];
  for (size_t l = 0; l < N; ++l) rows[l] = int(l) < nr ? in.base + std::ptrdiff_t(y0 + int(l)) * in.row_stride : nullptr;
  const bool wide = in.bytes != 1;
  const hn::Vec<decltype(di)> shift_v = hn::Set(di, shift);
  hn::Vec<typename A::D> v[N];
  int x0 = 0;
  for (; x0 + int(N) <= w; x0 += int(N)) {
    for (size_t l = 0; l < N; ++l) {
      if (!rows[l]) {
        v[l] = hn::Zero(d);
        continue;
      }
      // N rows are read side by side, N samples at a time: more streams than the hardware
      // prefetchers follow, so fetch each row a few blocks ahead.
      hwy::Prefetch(rows[l] + (x0 + 8 * int(N)) * (wide ? 2 : 1));
      hn::Vec<decltype(di)> iv;
      if (!wide) {
        iv = hn::BitCast(di, hn::PromoteTo(du32, hn::LoadU(du8, rows[l] + x0)));
      } else {
        iv = hn::BitCast(di, hn::PromoteTo(du32, hn::LoadU(du16, reinterpret_cast<const uint16_t*>(rows[l]) + x0)));
      }
      // Samples times 2^shift (exact: 16-bit samples and shift <= 14 stay below 2^31).
      if constexpr (std::is_same_v<typename A::T, float>) {
        v[l] = hn::ConvertTo(d, shift ? hn::Shl(iv, shift_v) : iv);
      } else {
        v[l] = hn::Shl(iv, shift_v);
      }
    }
    TransposeSquare(d, v);
    for (size_t j = 0; j < N; ++j) hn::StoreU(v[j], d, band + (std::size_t(x0) + j) * N);
  }
  return x0;
#else
  (void)d, (void)in, (void)y0, (void)nr, (void)w, (void)shift, (void)band;
  return 0;
#endif
}

// The transposed band back into rows (nr of them, starting at dst, row stride S).
template <class A>
HWY_INLINE int TransposeStoreBand(typename A::D d, const typename A::T* band, int nr, int w,
                                  typename A::T* dst, std::ptrdiff_t S) {
#if !HWY_HAVE_SCALABLE && HWY_TARGET != HWY_SCALAR
  constexpr size_t N = hn::MaxLanes(typename A::D());
  if (N < 2) return 0;
  hn::Vec<typename A::D> v[N];
  int x0 = 0;
  for (; x0 + int(N) <= w; x0 += int(N)) {
    for (size_t j = 0; j < N; ++j) v[j] = hn::LoadU(d, band + (std::size_t(x0) + j) * N);
    TransposeSquare(d, v);
    for (int l = 0; l < nr; ++l) hn::StoreU(v[l], d, dst + l * S + x0);
  }
  return x0;
#else
  (void)d, (void)band, (void)nr, (void)w, (void)dst, (void)S;
  return 0;
#endif
}

// Vertical forward step of row y over the whole width: row -= sum_l lower[y][l] prev[l-1] (prev:
// the rows y-1, y-2, ...; only min(m, y - first) of them exist: the recursion starts at row
// `first`, from zero).
template <class A>
HWY_INLINE void RowForward(typename A::D d, const LinePlan& cols, int w, int y, int first, typename A::T* row,
                           typename A::T* const* prev) {
  using T = typename A::T;
  const size_t N = hn::Lanes(d);
  const int m = cols.m;
  const T* L = A::lower(cols) + std::size_t(y) * m;
  if (m == 2 && y - first >= 2) {
    const T l1 = L[0], l2 = L[1];
    const T* p1 = prev[0];
    const T* p2 = prev[1];
    for (int x = 0; x < w; x += int(N)) {
      const auto v = A::NegMulAdd(d, l2, hn::LoadU(d, p2 + x), hn::LoadU(d, row + x));
      hn::StoreU(A::NegMulAdd(d, l1, hn::LoadU(d, p1 + x), v), d, row + x);
    }
    return;
  }
  for (int x = 0; x < w; x += int(N)) {
    auto v = hn::LoadU(d, row + x);
    for (int l = 1; l <= m && l <= y - first; ++l) v = A::NegMulAdd(d, L[l - 1], hn::LoadU(d, prev[l - 1] + x), v);
    hn::StoreU(v, d, row + x);
  }
}

// Vertical backward step of row y: out = inv_diag[y] f - sum_l upper[y][l] next[l-1], where a null
// next row (beyond the end, or beyond the band's look-ahead) counts as zero.
template <class A>
HWY_INLINE void RowBackward(typename A::D d, const LinePlan& cols, int w, int y, const typename A::T* f,
                            const typename A::T* const* next, typename A::T* out, typename A::T* plane) {
  using T = typename A::T;
  const size_t N = hn::Lanes(d);
  const int m = cols.m;
  const T* U = A::upper(cols) + std::size_t(y) * m;
  const T g = A::inv_diag(cols)[y];
  const bool stream = plane && reinterpret_cast<uintptr_t>(plane) % (N * sizeof(T)) == 0;
  if (m == 2 && next[0] && next[1]) {
    const T u1 = U[0], u2 = U[1];
    const T* n1 = next[0];
    const T* n2 = next[1];
    for (int x = 0; x < w; x += int(N)) {
      const auto c = A::NegMulAdd(d, u1, hn::LoadU(d, n1 + x), A::Mul(d, g, hn::LoadU(d, f + x)));
      const auto v = A::NegMulAdd(d, u2, hn::LoadU(d, n2 + x), c);
      hn::StoreU(v, d, out + x);
      if (stream) hn::Stream(v, d, plane + x);
      else if (plane) hn::StoreU(v, d, plane + x);
    }
    return;
  }
  for (int x = 0; x < w; x += int(N)) {
    auto c = A::Mul(d, g, hn::LoadU(d, f + x));
    for (int l = 1; l <= m; ++l)
      if (next[l - 1]) c = A::NegMulAdd(d, U[l - 1], hn::LoadU(d, next[l - 1] + x), c);
    hn::StoreU(c, d, out + x);
    if (stream) hn::Stream(c, d, plane + x);
    else if (plane) hn::StoreU(c, d, plane + x);
  }
}

// Rows of a ring buffer: row y at base + (y mod rows) * stride.
template <typename T>
struct RowRing {
  T* base;
  int rows;
  std::ptrdiff_t stride;
  T* row(int y) const { return base + std::ptrdiff_t(y % rows) * stride; }
};

// Rows, then columns, streaming, for the output rows [p0, p1) (a piece, prefilter_piece_row):
// bands of N rows are filtered along x in transposed form and written into a ring of rows, where
// they take the vertical FIR (if any) and the forward recursion, which starts lead_rows above p0
// from zero (at row 0 exactly); every kVerticalBand output rows from p0, the backward recursion
// runs from `settle` rows below the band (from the true last row near the end: exact there) up
// through the band, and hands each finished row to row_done(y, row). The lead and the look-ahead
// make the truncated recursions agree with the exact ones to 1e-10 relative
// (LinePlan::lead_rows, settle_rows), and the working set stays a few hundred rows instead of
// whole planes.
// direct_out: when non-null, finished rows are written straight into this plane (layout
// indexing) and row_done is not called (the float path: same type, no conversion).
// kFloatSamples: float32 input samples (ChannelSource::bytes == 4, the float path only), a
// separate instantiation so that the 8/16-bit one is compiled exactly as before it existed.
template <class A, bool kFloatSamples = false, class RowDone>
void PrefilterPlane(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                    const PlaneLayout& layout, int p0, int p1, int input_shift, typename A::T* scratch,
                    typename A::T* direct_out, RowDone&& row_done) {
  using T = typename A::T;
  const typename A::D d;
  const size_t N = hn::Lanes(d);
  const int w = layout.width, h = layout.height, m = cols.m;
  const detail::RingSizes rs = detail::ring_sizes(cols, int(N));
  const std::ptrdiff_t S = rs.stride(w);
  // Four transposed bands of N rows (raw, and their FIR output), then the rings.
  T* band[4];
  T* fir_out[4];
  for (int k = 0; k < 4; ++k) {
    band[k] = scratch + std::size_t(k) * std::size_t(w) * N;
    fir_out[k] = scratch + std::size_t(4 + k) * std::size_t(w) * N;
  }
  const RowRing<T> fring{scratch + std::size_t(8) * std::size_t(w) * N, rs.forward_rows, S};
  const RowRing<T> hring{fring.base + std::size_t(rs.forward_rows) * S, rs.fir_rows, S};
  const RowRing<T> cring{hring.base + std::size_t(rs.fir_rows) * S, m + 1, S};
  const bool vertical_fir = !cols.fir.empty();
  const int r = int(cols.fir.size()) / 2;
  // The vertical FIR's input rows of one output row (no allocation per frame: a fixed array; wider
  // FIRs, which no generated kernel has, look their rows up per vector as before).
  constexpr int kMaxHoistedFirHalf = 8;
  const T* fir_inputs[2 * kMaxHoistedFirHalf + 1];
  const RowRing<T>& hdst = vertical_fir ? hring : fring;
  // The forward recursion's first row, and the first row filtered along x (the FIR's reach above
  // it, rounded down to a multiple of N: a band of N rows is stored contiguously, so it must not
  // wrap around the rings, whose sizes are multiples of N).
  const int first = std::max(0, p0 - cols.lead_rows);
  int h_done = std::max(0, first - r) / int(N) * int(N), f_done = first;

  // Loads and filters along x the band of rows y0.. (up to N) into buf; returns its row count.
  auto load_band = [&](int y0, T* buf) {
    const int nr = std::min(int(N), h - y0);
    int blocked;
    if constexpr (kFloatSamples) {
      blocked = TransposeLoadBandF32<A>(d, in, y0, nr, w, buf);
    } else {
      blocked = TransposeLoadBand<A>(d, in, y0, nr, w, input_shift, buf);
    }
    for (int l = 0; l < int(N); ++l) {
      if (l >= nr) {
        for (int x = blocked; x < w; ++x) buf[std::size_t(x) * N + l] = T(0);
        continue;
      }
      const uint8_t* src = in.base + std::ptrdiff_t(y0 + l) * in.row_stride;
      if constexpr (kFloatSamples) {  // taken as they are
        for (int x = blocked; x < w; ++x) {
          float f;
          std::memcpy(&f, src + x * in.step, 4);
          buf[std::size_t(x) * N + l] = T(f);
        }
        continue;
      }
      for (int x = blocked; x < w; ++x) {
        uint32_t v;
        if (in.bytes == 1) {
          v = src[x * in.step];
        } else {
          uint16_t u;
          std::memcpy(&u, src + x * in.step, 2);
          v = u;
        }
        buf[std::size_t(x) * N + l] = T(v) * T(1 << input_shift);
      }
    }
    return nr;
  };
  auto store_band = [&](int y0, int nr, const T* line) {
    const int stored = TransposeStoreBand<A>(d, line, nr, w, hdst.row(y0), S);
    for (int l = 0; l < nr; ++l) {
      T* dst = hdst.row(y0 + l);
      for (int x = stored; x < w; ++x) dst[x] = line[std::size_t(x) * N + l];
    }
  };
  // Four bands of N rows at a time (fewer when fewer rows remain), filtered along x together.
  auto produce_band = [&]() {
    const int y0 = h_done;
    int nr[4] = {0, 0, 0, 0};
    T* line[4];
    int bands = 0, y = y0;
    for (; bands < 4 && y < h; ++bands) {
      nr[bands] = load_band(y, band[bands]);
      line[bands] = band[bands];
      y += nr[bands];
    }
    if (!rows.fir.empty()) {
      for (int k = 0; k < bands; ++k) {
        LineFir<A>(d, rows, band[k], std::ptrdiff_t(N), fir_out[k], std::ptrdiff_t(N), w, 1);
        line[k] = fir_out[k];
      }
    }
    if (rows.m == 2 && rows.n >= 2 && bands == 4) {
      LineForward4<A>(d, rows, line[0], line[1], line[2], line[3], std::ptrdiff_t(N));
      LineBackward4<A>(d, rows, line[0], line[1], line[2], line[3], std::ptrdiff_t(N));
    } else if (rows.m > 0) {
      for (int k = 0; k < bands; ++k) {
        LineForward<A>(d, rows, line[k], std::ptrdiff_t(N));
        LineBackward<A>(d, rows, line[k], std::ptrdiff_t(N));
      }
    }
    for (int k = 0, yk = y0; k < bands; yk += nr[k], ++k) store_band(yk, nr[k], line[k]);
    h_done = y;
  };

  auto forward_row = [&](int y) {
    T* row = fring.row(y);
    if (vertical_fir) {
      // F row y = sum_j fir[r + j] H row extend(y + j); the rows once per output row, not per vector.
      const T* f = A::fir(cols);
      if (r <= kMaxHoistedFirHalf) {
        for (int j = -r; j <= r; ++j) fir_inputs[r + j] = hring.row(int(extend_index(y + j, h, cols.mode)));
        for (int x = 0; x < w; x += int(N)) {
          auto acc = hn::Zero(d);
          for (int j = -r; j <= r; ++j) acc = A::MulAdd(d, f[r + j], hn::LoadU(d, fir_inputs[r + j] + x), acc);
          hn::StoreU(acc, d, row + x);
        }
      } else {
        for (int x = 0; x < w; x += int(N)) {
          auto acc = hn::Zero(d);
          for (int j = -r; j <= r; ++j)
            acc = A::MulAdd(d, f[r + j], hn::LoadU(d, hring.row(int(extend_index(y + j, h, cols.mode))) + x), acc);
          hn::StoreU(acc, d, row + x);
        }
      }
    }
    if (m > 0) {
      T* prev[detail::kMaxIfirHalf];
      for (int l = 1; l <= m; ++l) prev[l - 1] = y - l >= first ? fring.row(y - l) : nullptr;
      RowForward<A>(d, cols, w, y, first, row, prev);
    }
  };

  auto produce_forward = [&](int upto) {
    while (f_done < upto) {
      const int need = vertical_fir ? std::min(h, f_done + r + 1) : f_done + 1;
      while (h_done < need) produce_band();
      forward_row(f_done++);
    }
  };

  const int B = detail::kVerticalBand;
  for (int y0 = p0; y0 < p1; y0 += B) {
    const int yb = std::min(p1, y0 + B);
    const int y_end = yb + rs.settle >= h ? h : yb + rs.settle;
    produce_forward(y_end);
    // The recursion's state lives in the small ring (in cache); the band's rows also go to the
    // output plane when it has the work type, written with streaming stores: the plane is far
    // larger than the caches and is only read again by the gather, so fetching its lines before
    // overwriting them (what an ordinary store does) would be wasted memory traffic.
    for (int y = y_end - 1; y >= y0; --y) {
      T* out = cring.row(y);
      T* plane = direct_out && y < yb ? direct_out + layout.index(0, y) : nullptr;
      if (m > 0) {
        const T* next[detail::kMaxIfirHalf];
        for (int l = 1; l <= m; ++l) next[l - 1] = y + l < y_end ? cring.row(y + l) : nullptr;
        RowBackward<A>(d, cols, w, y, fring.row(y), next, out, plane);
      } else {
        std::memcpy(plane ? plane : out, fring.row(y), sizeof(T) * std::size_t(w));
      }
      if (y < yb && !direct_out) row_done(y, out);
    }
  }
}

// detail::fill_padding_columns for the rows y0 <= y < y1, the margins copied by vectors (reversed
// rows for the symmetric rules, a broadcast for clamp) where the sizes allow; the same values.
template <typename T>
void FillPaddingColumns(T* plane, const PlaneLayout& l, Border mode, int y0, int y1) {
  const hn::CappedTag<T, 16> d;
  const int N = int(hn::Lanes(d)), w = l.width, p = l.pad;
  const bool half = mode == Border::kHalfSymmetric || mode == Border::kConstant;
  const bool whole = mode == Border::kWholeSymmetric, clamp = mode == Border::kClamp;
  if (p % N != 0 || w < p + 2 || !(half || whole || clamp) || l.height < 1) {
    detail::fill_padding_columns(plane, l, mode, y0, y1);
    return;
  }
  // Half-symmetric: row[-1 - k] = row[k] and row[w + k] = row[w - 1 - k]; whole-symmetric: one
  // sample further in (the edge sample is not repeated).
  const int in = whole ? 1 : 0;
  for (int y = y0; y < y1; ++y) {
    T* row = plane + l.index(0, y);
    if (clamp) {
      const auto a = hn::Set(d, row[0]), b = hn::Set(d, row[w - 1]);
      for (int k = 0; k < p; k += N) hn::StoreU(a, d, row - p + k), hn::StoreU(b, d, row + w + k);
      continue;
    }
    for (int k = 0; k < p; k += N) {
      hn::StoreU(hn::Reverse(d, hn::LoadU(d, row + p - k - N + in)), d, row - p + k);
      hn::StoreU(hn::Reverse(d, hn::LoadU(d, row + w - k - N - in)), d, row + w + k);
    }
  }
}

// Piece k: its rows and their margins (the rows above and below the image come after every
// piece, prefilter_finish_rows).
void PrefilterPieceF32(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                       const PlaneLayout& layout, int y0, int y1, float* plane, float* scratch) {
  if (in.bytes == 4) {
    PrefilterPlane<FloatArith, true>(in, rows, cols, layout, y0, y1, 0, scratch, plane, [](int, const float*) {});
  } else {
    PrefilterPlane<FloatArith>(in, rows, cols, layout, y0, y1, 0, scratch, plane, [](int, const float*) {});
  }
  hwy::FlushStream();  // the rows were written with streaming stores, which are weakly ordered
  FillPaddingColumns(plane, layout, rows.mode, y0, y1);
}

void PrefilterPieceFixed(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                         const FixedFormat& q, const PlaneLayout& layout, int y0, int y1, int32_t* scratch,
                         int16_t* plane) {
  // Q(work) int32 -> Q(coeff) int16, rounded and saturated, row by row as rows finish.
  const hn::ScalableTag<int32_t> d32;
  const hn::Rebind<int16_t, decltype(d32)> d16;
  const size_t N = hn::Lanes(d32);
  const int sh = q.work_bits - q.coeff_bits;
  const auto round = hn::Set(d32, sh ? 1 << (sh - 1) : 0);
  PrefilterPlane<FixedArith>(in, rows, cols, layout, y0, y1, q.work_bits, scratch, nullptr, [&](int y, const int32_t* src) {
    int16_t* dst = plane + layout.index(0, y);
    int x = 0;
    for (; x + int(N) <= layout.width; x += int(N)) {
      const auto v = hn::ShiftRightSame(hn::Add(hn::LoadU(d32, src + x), round), sh);
      hn::StoreU(hn::DemoteTo(d16, v), d16, dst + x);  // DemoteTo saturates
    }
    for (; x < layout.width; ++x) dst[x] = detail::saturate_i16(detail::round_shift(src[x], sh));
  });
  FillPaddingColumns(plane, layout, rows.mode, y0, y1);
}

}  // namespace HWY_NAMESPACE
}  // namespace engine
}  // namespace rt_resample
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace rt_resample {
namespace engine {

HWY_EXPORT(PrefilterPieceF32);
HWY_EXPORT(PrefilterPieceFixed);

namespace {
void check_plans(const LinePlan& rows, const LinePlan& cols, const PlaneLayout& layout) {
  if (rows.n != layout.width || cols.n != layout.height)
    throw std::invalid_argument("prefilter: line plans do not match the plane size");
}
// Fixed point's Q formats are derived for integer samples; float samples take the float path.
void check_fixed_source(const ChannelSource& in) {
  if (in.bytes != 1 && in.bytes != 2)
    throw std::invalid_argument("prefilter_fixed: 8- or 16-bit samples only (float32 samples use prefilter_f32)");
}
}  // namespace

std::size_t prefilter_scratch_elements(const PlaneLayout& layout, const LinePlan& cols, int lanes) {
  // Eight transposed bands of the vector (four in flight, four FIR outputs), then the rings
  // (sized for that vector too).
  if (lanes <= 0 || lanes > detail::kMaxLanes) lanes = detail::kMaxLanes;
  const detail::RingSizes rs = detail::ring_sizes(cols, lanes);
  return 8 * std::size_t(layout.width) * std::size_t(lanes) +
         std::size_t(rs.forward_rows + rs.fir_rows + cols.m + 1) * std::size_t(rs.stride(layout.width));
}

// Pieces of at least kPrefilterPieceRows rows (one piece below twice that): 2 at 1080p, 4 at 2160p.
// Each piece after the first filters lead_rows more rows (14-30 for the sacht kernels: 1-3 % of a
// 1080-row channel with 2 pieces; not measurable in rt-bench's one-thread prefilter times), and
// two pieces per channel is what a 2-core machine needs for a gray frame; 4 threads share a
// 1080p gray frame's prefilter 2 ways (smaller pieces would split it 4 ways at twice the lead).
int prefilter_pieces(const LinePlan& cols) {
  return std::max(1, std::min(64, cols.n / detail::kPrefilterPieceRows));
}

int prefilter_piece_row(const LinePlan& cols, int k) {
  const int pieces = prefilter_pieces(cols);
  if (k < 0 || k > pieces) throw std::invalid_argument("prefilter: piece " + std::to_string(k) + " of " + std::to_string(pieces));
  // Equal pieces (threads sharing them finish together); each starts its own backward sweeps.
  return int(int64_t(cols.n) * k / pieces);
}

void prefilter_piece_f32(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                         const PlaneLayout& layout, int piece, float* plane, float* scratch) {
  check_plans(rows, cols, layout);
  const int y0 = prefilter_piece_row(cols, piece), y1 = prefilter_piece_row(cols, piece + 1);
  HWY_DYNAMIC_DISPATCH(PrefilterPieceF32)(in, rows, cols, layout, y0, y1, plane, scratch);
}

void prefilter_piece_fixed(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                           const FixedFormat& q, const PlaneLayout& layout, int piece, int32_t* scratch,
                           int16_t* plane) {
  check_plans(rows, cols, layout);
  check_fixed_source(in);
  const int y0 = prefilter_piece_row(cols, piece), y1 = prefilter_piece_row(cols, piece + 1);
  HWY_DYNAMIC_DISPATCH(PrefilterPieceFixed)(in, rows, cols, q, layout, y0, y1, scratch, plane);
}

void prefilter_finish_rows(float* plane, const PlaneLayout& layout, Border mode) {
  detail::fill_padding_rows(plane, layout, mode == Border::kConstant ? Border::kHalfSymmetric : mode);
}
void prefilter_finish_rows(int16_t* plane, const PlaneLayout& layout, Border mode) {
  detail::fill_padding_rows(plane, layout, mode == Border::kConstant ? Border::kHalfSymmetric : mode);
}

void prefilter_f32(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                   const PlaneLayout& layout, float* plane, float* scratch) {
  for (int k = 0; k < prefilter_pieces(cols); ++k) prefilter_piece_f32(in, rows, cols, layout, k, plane, scratch);
  prefilter_finish_rows(plane, layout, rows.mode);
}

void prefilter_fixed(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                     const FixedFormat& q, const PlaneLayout& layout, int32_t* scratch, int16_t* plane) {
  for (int k = 0; k < prefilter_pieces(cols); ++k)
    prefilter_piece_fixed(in, rows, cols, q, layout, k, scratch, plane);
  prefilter_finish_rows(plane, layout, rows.mode);
}

namespace reference {

namespace {
// One line, in place, scalar: FIR, forward, backward. `streaming`: the streaming kernel's order
// of work, in the pieces of prefilter_piece_row: per piece the forward recursion from zero
// p.lead_rows before it (from the line's start for the first), then the backward recursion in
// sweeps of kVerticalBand samples from the piece's start, each started p.settle_rows further on
// from zero; otherwise one exact forward and one exact backward sweep.
template <typename T, typename MulFn>
void filter_line(const LinePlan& p, const T* fir, const T* lower, const T* upper, const T* inv,
                 std::vector<T>& v, std::vector<T>& tmp, MulFn mul, bool streaming) {
  const int n = p.n, m = p.m;
  if (!p.fir.empty()) {
    const int r = int(p.fir.size()) / 2;
    tmp = v;
    for (int i = 0; i < n; ++i) {
      T acc = T(0);
      for (int j = -r; j <= r; ++j) acc = acc + mul(fir[r + j], tmp[extend_index(i + j, n, p.mode)]);
      v[i] = acc;
    }
  }
  if (m == 0) return;
  const int pieces = streaming ? prefilter_pieces(p) : 1;
  const int band = streaming ? detail::kVerticalBand : n, settle = streaming ? p.settle_rows : 0;
  std::vector<T> f(static_cast<std::size_t>(n)), c(static_cast<std::size_t>(n));
  tmp.assign(std::size_t(n), T(0));
  for (int k = 0; k < pieces; ++k) {
    const int p0 = streaming ? prefilter_piece_row(p, k) : 0, p1 = streaming ? prefilter_piece_row(p, k + 1) : n;
    const int first = std::max(0, p0 - p.lead_rows);
    const int last = p1 + settle >= n || band == n ? n : p1 + settle;  // the last sweep's end
    for (int i = first; i < last; ++i) {
      f[i] = v[i];
      for (int l = 1; l <= m && l <= i - first; ++l) f[i] = f[i] - mul(lower[i * m + l - 1], f[i - l]);
    }
    for (int i0 = p0; i0 < p1; i0 += band) {
      const int ib = std::min(p1, i0 + band);
      const int end = ib + settle >= n || band == n ? n : ib + settle;
      for (int i = end - 1; i >= i0; --i) {
        T s = mul(inv[i], f[i]);
        for (int l = 1; l <= m && i + l < end; ++l) s = s - mul(upper[i * m + l - 1], c[i + l]);
        c[i] = s;
      }
      for (int i = i0; i < ib; ++i) tmp[i] = c[i];
    }
  }
  v = tmp;
}

template <typename T, typename MulFn>
void prefilter_plane(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                     const PlaneLayout& layout, int shift, const T* const* rc, const T* const* cc,
                     T* work, MulFn mul, bool banded_columns) {
  std::vector<T> v, tmp;
  v.resize(layout.width);
  for (int y = 0; y < layout.height; ++y) {
    if (in.bytes == 4) {
      for (int x = 0; x < layout.width; ++x) v[x] = T(detail::read_sample_f32(in, x, y));
    } else {
      for (int x = 0; x < layout.width; ++x) v[x] = T(detail::read_sample(in, x, y)) * T(1 << shift);
    }
    filter_line(rows, rc[0], rc[1], rc[2], rc[3], v, tmp, mul, false);
    for (int x = 0; x < layout.width; ++x) work[layout.index(x, y)] = v[x];
  }
  v.resize(layout.height);
  for (int x = 0; x < layout.width; ++x) {
    for (int y = 0; y < layout.height; ++y) v[y] = work[layout.index(x, y)];
    filter_line(cols, cc[0], cc[1], cc[2], cc[3], v, tmp, mul, banded_columns);
    for (int y = 0; y < layout.height; ++y) work[layout.index(x, y)] = v[y];
  }
}
}  // namespace

void prefilter_f32(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                   const PlaneLayout& layout, float* plane, float* /*scratch*/) {
  check_plans(rows, cols, layout);
  const float* rc[4] = {rows.fir_f.data(), rows.lower_f.data(), rows.upper_f.data(), rows.inv_diag_f.data()};
  const float* cc[4] = {cols.fir_f.data(), cols.lower_f.data(), cols.upper_f.data(), cols.inv_diag_f.data()};
  prefilter_plane<float>(in, rows, cols, layout, 0, rc, cc, plane, [](float c, float v) { return c * v; }, false);
  detail::fill_padding(plane, layout, rows.mode);
}

void prefilter_fixed(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                     const FixedFormat& q, const PlaneLayout& layout, int32_t* /*scratch*/, int16_t* plane) {
  check_plans(rows, cols, layout);
  check_fixed_source(in);
  const int32_t* rc[4] = {rows.fir_q.data(), rows.lower_q.data(), rows.upper_q.data(), rows.inv_diag_q.data()};
  const int32_t* cc[4] = {cols.fir_q.data(), cols.lower_q.data(), cols.upper_q.data(), cols.inv_diag_q.data()};
  std::vector<int32_t> work(layout.elements());
  prefilter_plane<int32_t>(in, rows, cols, layout, q.work_bits, rc, cc, work.data(), detail::mul_q15, true);
  const int sh = q.work_bits - q.coeff_bits;
  for (int y = 0; y < layout.height; ++y)
    for (int x = 0; x < layout.width; ++x)
      plane[layout.index(x, y)] = detail::saturate_i16(detail::round_shift(work[layout.index(x, y)], sh));
  detail::fill_padding(plane, layout, rows.mode);
}

}  // namespace reference
}  // namespace engine
}  // namespace rt_resample
#endif  // HWY_ONCE
