// Interleaved <-> planar 8-bit rows (the engine's unpack / pack stages), Highway kernels with
// scalar references in namespace reference.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "rt_resample/engine/stages.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/engine/pack.cpp"  // relative to rt_resample/
#include <hwy/foreach_target.h>                 // IWYU pragma: keep
#include <hwy/cache_control.h>
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace rt_resample {
namespace engine {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void UnpackRow(const uint8_t* src, int step, const int* offsets, int channels, int n,
               uint8_t* const* dst) {
  const hn::ScalableTag<uint8_t> d;
  const int N = int(hn::Lanes(d));
  int i = 0;
  // The planar rows are read again only by the prefilter, channel after channel, long after the
  // whole frame is unpacked: streaming stores (where the rows are vector-aligned) skip fetching
  // lines that are only overwritten (measured: RGB24 unpack + prefilter ~5 % faster).
  bool aligned = true;
  for (int c = 0; c < channels; ++c) aligned = aligned && reinterpret_cast<uintptr_t>(dst[c]) % unsigned(N) == 0;
  auto put = [aligned, d](hn::Vec<decltype(d)> v, uint8_t* p) {
    if (aligned) hn::Stream(v, d, p);
    else hn::StoreU(v, d, p);
  };
  // (Sizeless SVE vectors allow no arrays and no ?: between them: plain branches.)
  if (step == 2) {
    for (; i + N <= n; i += N) {
      hn::Vec<decltype(d)> v0, v1;
      hn::LoadInterleaved2(d, src + 2 * i, v0, v1);
      for (int c = 0; c < channels; ++c) {
        if (offsets[c] == 0) put(v0, dst[c] + i);
        else put(v1, dst[c] + i);
      }
    }
  } else if (step == 3) {
    for (; i + N <= n; i += N) {
      hn::Vec<decltype(d)> v0, v1, v2;
      hn::LoadInterleaved3(d, src + 3 * i, v0, v1, v2);
      for (int c = 0; c < channels; ++c) {
        if (offsets[c] == 0) put(v0, dst[c] + i);
        else if (offsets[c] == 1) put(v1, dst[c] + i);
        else put(v2, dst[c] + i);
      }
    }
  } else if (step == 4) {
    for (; i + N <= n; i += N) {
      hn::Vec<decltype(d)> v0, v1, v2, v3;
      hn::LoadInterleaved4(d, src + 4 * i, v0, v1, v2, v3);
      for (int c = 0; c < channels; ++c) {
        const int o = offsets[c];
        if (o == 0) put(v0, dst[c] + i);
        else if (o == 1) put(v1, dst[c] + i);
        else if (o == 2) put(v2, dst[c] + i);
        else put(v3, dst[c] + i);
      }
    }
  }
  for (; i < n; ++i)
    for (int c = 0; c < channels; ++c) dst[c][i] = src[std::ptrdiff_t(i) * step + offsets[c]];
  if (aligned) hwy::FlushStream();  // streaming stores are weakly ordered: visible before return
}

void PackRow(const uint8_t* const* src, int channels, int n, uint8_t* dst) {
  const hn::ScalableTag<uint8_t> d;
  const int N = int(hn::Lanes(d));
  int i = 0;
  if (channels == 2) {
    for (; i + N <= n; i += N) hn::StoreInterleaved2(hn::LoadU(d, src[0] + i), hn::LoadU(d, src[1] + i), d, dst + 2 * i);
  } else if (channels == 3) {
    for (; i + N <= n; i += N)
      hn::StoreInterleaved3(hn::LoadU(d, src[0] + i), hn::LoadU(d, src[1] + i), hn::LoadU(d, src[2] + i), d, dst + 3 * i);
  } else if (channels == 4) {
    for (; i + N <= n; i += N)
      hn::StoreInterleaved4(hn::LoadU(d, src[0] + i), hn::LoadU(d, src[1] + i), hn::LoadU(d, src[2] + i),
                            hn::LoadU(d, src[3] + i), d, dst + 4 * i);
  }
  for (; i < n; ++i)
    for (int c = 0; c < channels; ++c) dst[std::ptrdiff_t(i) * channels + c] = src[c][i];
}

// Float lanes rounded to 8 bits as convert_f32_to_u8 rounds (clamp to [0, 255], nearest, ties to
// even). Rounding first and then saturating to [0, 255] (DemoteTo saturates) is the same as
// clamping first for every |v| < 2^31; the engine's values are bounded far below that (255 times
// the kernel's gains), so the float clamp is left out.
template <class DF>
HWY_INLINE hn::Vec<hn::Rebind<uint8_t, DF>> RoundToU8(DF, hn::Vec<DF> v) {
  return hn::DemoteTo(hn::Rebind<uint8_t, DF>(), hn::NearestInt(v));
}

// A YUYV row from its luma row (2 * pairs samples) and chroma rows (pairs samples each): Y0 U Y1 V
// per pair. The luma row is split into even and odd samples by an interleaved load.
void PackYuyvRow(const uint8_t* y, const uint8_t* u, const uint8_t* v, int pairs, uint8_t* dst) {
  const hn::ScalableTag<uint8_t> d;
  const int N = int(hn::Lanes(d));
  int i = 0;
  for (; i + N <= pairs; i += N) {
    hn::Vec<decltype(d)> ye, yo;
    hn::LoadInterleaved2(d, y + 2 * i, ye, yo);
    hn::StoreInterleaved4(ye, hn::LoadU(d, u + i), yo, hn::LoadU(d, v + i), d, dst + 4 * i);
  }
  if (i < pairs) reference::pack_yuyv_row(y + 2 * i, u + i, v + i, pairs - i, dst + std::ptrdiff_t(4) * i);
}

// The same from the float gather's rows, rounded as PackRowF32 rounds, in the same pass.
void PackYuyvRowF32(const float* y, const float* u, const float* v, int pairs, uint8_t* dst) {
  const hn::ScalableTag<float> df;
  const hn::Rebind<uint8_t, decltype(df)> du8;
  const int N = int(hn::Lanes(df));
  int i = 0;
  for (; i + N <= pairs; i += N) {
    hn::Vec<decltype(df)> ye, yo;
    hn::LoadInterleaved2(df, y + 2 * i, ye, yo);
    hn::StoreInterleaved4(RoundToU8(df, ye), RoundToU8(df, hn::LoadU(df, u + i)), RoundToU8(df, yo),
                          RoundToU8(df, hn::LoadU(df, v + i)), du8, dst + 4 * i);
  }
  if (i < pairs) reference::pack_yuyv_row_f32(y + 2 * i, u + i, v + i, pairs - i, dst + std::ptrdiff_t(4) * i);
}

// The float gather's rows rounded to 8 bits and interleaved in one pass (convert_f32_to_u8's
// arithmetic: clamped to [0, 255], rounded to nearest, ties to even).
void PackRowF32(const float* const* src, int channels, int n, uint8_t* dst) {
  const hn::ScalableTag<float> df;
  const hn::Rebind<uint8_t, decltype(df)> du8;
  const int N = int(hn::Lanes(df));
  auto to_u8 = [&](const float* p) { return RoundToU8(df, hn::LoadU(df, p)); };
  int i = 0;
#if HWY_TARGET == HWY_AVX3
  if (channels == 3) {
    // 64 pixels at a time: four rounded vectors of a channel packed into one of 64 bytes
    // (saturating packs, then the lanes put back in order), one full-width interleaving store.
    const hn::ScalableTag<uint8_t> d8;
    const __m512i order = _mm512_setr_epi32(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15);
    auto pack64 = [&](const float* p) {
      const __m512i a = hn::NearestInt(hn::LoadU(df, p)).raw, b = hn::NearestInt(hn::LoadU(df, p + 16)).raw;
      const __m512i c = hn::NearestInt(hn::LoadU(df, p + 32)).raw, e = hn::NearestInt(hn::LoadU(df, p + 48)).raw;
      // packs/packus work within 128-bit blocks: block k holds a[4k..4k+3], b[..], c[..], e[..].
      const __m512i u = _mm512_packus_epi16(_mm512_packs_epi32(a, b), _mm512_packs_epi32(c, e));
      return hn::Vec<decltype(d8)>{_mm512_permutexvar_epi32(order, u)};
    };
    for (; i + 64 <= n; i += 64) hn::StoreInterleaved3(pack64(src[0] + i), pack64(src[1] + i), pack64(src[2] + i), d8, dst + 3 * i);
  }
#endif
  if (channels == 1) {
    for (; i + N <= n; i += N) hn::StoreU(to_u8(src[0] + i), du8, dst + i);
  } else if (channels == 2) {
    for (; i + N <= n; i += N) hn::StoreInterleaved2(to_u8(src[0] + i), to_u8(src[1] + i), du8, dst + 2 * i);
  } else if (channels == 3) {
    for (; i + N <= n; i += N)
      hn::StoreInterleaved3(to_u8(src[0] + i), to_u8(src[1] + i), to_u8(src[2] + i), du8, dst + 3 * i);
  } else if (channels == 4) {
    for (; i + N <= n; i += N)
      hn::StoreInterleaved4(to_u8(src[0] + i), to_u8(src[1] + i), to_u8(src[2] + i), to_u8(src[3] + i), du8,
                            dst + 4 * i);
  }
  if (i < n) {  // the last pixels by the scalar definition
    const float* rest[4];
    for (int c = 0; c < channels; ++c) rest[c] = src[c] + i;
    reference::pack_row_f32(rest, channels, n - i, dst + std::ptrdiff_t(i) * channels);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace engine
}  // namespace rt_resample
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace rt_resample {
namespace engine {

HWY_EXPORT(UnpackRow);
HWY_EXPORT(PackRow);
HWY_EXPORT(PackRowF32);
HWY_EXPORT(PackYuyvRow);
HWY_EXPORT(PackYuyvRowF32);

void unpack_row(const uint8_t* src, int step, const int* offsets, int channels, int n, uint8_t* const* dst) {
  if (step == 1 && channels == 1 && offsets[0] == 0) {
    std::memcpy(dst[0], src, std::size_t(n));
    return;
  }
  HWY_DYNAMIC_DISPATCH(UnpackRow)(src, step, offsets, channels, n, dst);
}

void pack_row(const uint8_t* const* src, int channels, int n, uint8_t* dst) {
  if (channels == 1) {
    std::memcpy(dst, src[0], std::size_t(n));
    return;
  }
  HWY_DYNAMIC_DISPATCH(PackRow)(src, channels, n, dst);
}

void pack_row_f32(const float* const* src, int channels, int n, uint8_t* dst) {
  HWY_DYNAMIC_DISPATCH(PackRowF32)(src, channels, n, dst);
}

void pack_yuyv_row(const uint8_t* y, const uint8_t* u, const uint8_t* v, int pairs, uint8_t* dst) {
  HWY_DYNAMIC_DISPATCH(PackYuyvRow)(y, u, v, pairs, dst);
}

void pack_yuyv_row_f32(const float* y, const float* u, const float* v, int pairs, uint8_t* dst) {
  HWY_DYNAMIC_DISPATCH(PackYuyvRowF32)(y, u, v, pairs, dst);
}

namespace reference {
namespace {
uint8_t round_to_u8(float x) { return uint8_t(std::nearbyint(std::min(std::max(x, 0.0f), 255.0f))); }
}  // namespace
void pack_row_f32(const float* const* src, int channels, int n, uint8_t* dst) {
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < channels; ++c) dst[std::ptrdiff_t(i) * channels + c] = round_to_u8(src[c][i]);
}
void unpack_row(const uint8_t* src, int step, const int* offsets, int channels, int n, uint8_t* const* dst) {
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < channels; ++c) dst[c][i] = src[std::ptrdiff_t(i) * step + offsets[c]];
}
void pack_row(const uint8_t* const* src, int channels, int n, uint8_t* dst) {
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < channels; ++c) dst[std::ptrdiff_t(i) * channels + c] = src[c][i];
}
void pack_yuyv_row(const uint8_t* y, const uint8_t* u, const uint8_t* v, int pairs, uint8_t* dst) {
  for (int i = 0; i < pairs; ++i) {
    dst[4 * std::ptrdiff_t(i)] = y[2 * std::ptrdiff_t(i)];
    dst[4 * std::ptrdiff_t(i) + 1] = u[i];
    dst[4 * std::ptrdiff_t(i) + 2] = y[2 * std::ptrdiff_t(i) + 1];
    dst[4 * std::ptrdiff_t(i) + 3] = v[i];
  }
}
void pack_yuyv_row_f32(const float* y, const float* u, const float* v, int pairs, uint8_t* dst) {
  for (int i = 0; i < pairs; ++i) {
    dst[4 * std::ptrdiff_t(i)] = round_to_u8(y[2 * std::ptrdiff_t(i)]);
    dst[4 * std::ptrdiff_t(i) + 1] = round_to_u8(u[i]);
    dst[4 * std::ptrdiff_t(i) + 2] = round_to_u8(y[2 * std::ptrdiff_t(i) + 1]);
    dst[4 * std::ptrdiff_t(i) + 3] = round_to_u8(v[i]);
  }
}
}  // namespace reference

}  // namespace engine
}  // namespace rt_resample
#endif  // HWY_ONCE
