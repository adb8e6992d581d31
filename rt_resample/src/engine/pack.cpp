// Interleaved <-> planar 8-bit rows (the engine's unpack / pack stages), Highway kernels with
// scalar references in namespace reference.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "rt_resample/convert.h"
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

// One channel's row into an interleaved row whose other bytes stay as they are: dst[i * step +
// offset] = src[i]. What the gather writes for the channels that no single pack covers (YUYV's
// luma, step 2, and chroma, step 4): each group of `step` bytes is loaded, its byte `offset`
// replaced and stored back, the vector's worth of groups at once.
void StoreStridedRow(const uint8_t* src, int step, int offset, int n, uint8_t* dst) {
  const hn::ScalableTag<uint8_t> d;
  const int N = int(hn::Lanes(d));
  int i = 0;
  // (Sizeless SVE vectors allow no arrays of vectors: one branch per component.)
  if (step == 2) {
    for (; i + N <= n; i += N) {
      hn::Vec<decltype(d)> v0, v1;
      hn::LoadInterleaved2(d, dst + 2 * i, v0, v1);
      const auto s = hn::LoadU(d, src + i);
      if (offset == 0) v0 = s;
      else v1 = s;
      hn::StoreInterleaved2(v0, v1, d, dst + 2 * i);
    }
  } else if (step == 3) {
    for (; i + N <= n; i += N) {
      hn::Vec<decltype(d)> v0, v1, v2;
      hn::LoadInterleaved3(d, dst + 3 * i, v0, v1, v2);
      const auto s = hn::LoadU(d, src + i);
      if (offset == 0) v0 = s;
      else if (offset == 1) v1 = s;
      else v2 = s;
      hn::StoreInterleaved3(v0, v1, v2, d, dst + 3 * i);
    }
  } else if (step == 4) {
    for (; i + N <= n; i += N) {
      hn::Vec<decltype(d)> v0, v1, v2, v3;
      hn::LoadInterleaved4(d, dst + 4 * i, v0, v1, v2, v3);
      const auto s = hn::LoadU(d, src + i);
      if (offset == 0) v0 = s;
      else if (offset == 1) v1 = s;
      else if (offset == 2) v2 = s;
      else v3 = s;
      hn::StoreInterleaved4(v0, v1, v2, v3, d, dst + 4 * i);
    }
  }
  for (; i < n; ++i) dst[std::ptrdiff_t(i) * step + offset] = src[i];
}

// StoreStridedRow from the float gather's row, rounded as convert_f32_to_u8 rounds (see
// PackRowF32 for the clamp): one pass instead of convert_f32_to_u8 into a byte row and then
// StoreStridedRow.
void StoreStridedRowF32(const float* src, int step, int offset, int n, uint8_t* dst) {
  const hn::ScalableTag<float> df;
  const hn::Rebind<uint8_t, decltype(df)> du8;
  const int N = int(hn::Lanes(df));
  auto to_u8 = [&](const float* p) { return hn::DemoteTo(du8, hn::NearestInt(hn::LoadU(df, p))); };
  int i = 0;
  if (step == 2) {
    for (; i + N <= n; i += N) {
      hn::Vec<decltype(du8)> v0, v1;
      hn::LoadInterleaved2(du8, dst + 2 * i, v0, v1);
      if (offset == 0) v0 = to_u8(src + i);
      else v1 = to_u8(src + i);
      hn::StoreInterleaved2(v0, v1, du8, dst + 2 * i);
    }
  } else if (step == 4) {
    for (; i + N <= n; i += N) {
      hn::Vec<decltype(du8)> v0, v1, v2, v3;
      hn::LoadInterleaved4(du8, dst + 4 * i, v0, v1, v2, v3);
      if (offset == 0) v0 = to_u8(src + i);
      else if (offset == 1) v1 = to_u8(src + i);
      else if (offset == 2) v2 = to_u8(src + i);
      else v3 = to_u8(src + i);
      hn::StoreInterleaved4(v0, v1, v2, v3, du8, dst + 4 * i);
    }
  }
  if (i < n) reference::store_strided_row_f32(src + i, step, offset, n - i, dst + std::ptrdiff_t(i) * step);
}

// The float gather's rows rounded to 8 bits and interleaved in one pass (convert_f32_to_u8's
// arithmetic: clamped to [0, 255], rounded to nearest, ties to even).
void PackRowF32(const float* const* src, int channels, int n, uint8_t* dst) {
  const hn::ScalableTag<float> df;
  const hn::Rebind<uint8_t, decltype(df)> du8;
  const int N = int(hn::Lanes(df));
  // Rounding first and then saturating to [0, 255] (DemoteTo saturates) is the same as clamping
  // first for every |v| < 2^31; the engine's values are bounded far below that (255 times the
  // kernel's gains), so the float clamp is left out.
  auto to_u8 = [&](const float* p) { return hn::DemoteTo(du8, hn::NearestInt(hn::LoadU(df, p))); };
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
HWY_EXPORT(StoreStridedRow);
HWY_EXPORT(StoreStridedRowF32);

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

void store_strided_row(const uint8_t* src, int step, int offset, int n, uint8_t* dst) {
  if (step == 1) {
    std::memcpy(dst, src, std::size_t(n));
    return;
  }
  HWY_DYNAMIC_DISPATCH(StoreStridedRow)(src, step, offset, n, dst);
}

void store_strided_row_f32(const float* src, int step, int offset, int n, uint8_t* dst) {
  if (step == 1) {  // a planar channel (I420's U and V): the plain conversion
    convert_f32_to_u8(src, dst, std::size_t(n));
    return;
  }
  HWY_DYNAMIC_DISPATCH(StoreStridedRowF32)(src, step, offset, n, dst);
}

namespace reference {
void pack_row_f32(const float* const* src, int channels, int n, uint8_t* dst) {
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < channels; ++c)
      dst[std::ptrdiff_t(i) * channels + c] = uint8_t(std::nearbyint(std::min(std::max(src[c][i], 0.0f), 255.0f)));
}
void unpack_row(const uint8_t* src, int step, const int* offsets, int channels, int n, uint8_t* const* dst) {
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < channels; ++c) dst[c][i] = src[std::ptrdiff_t(i) * step + offsets[c]];
}
void pack_row(const uint8_t* const* src, int channels, int n, uint8_t* dst) {
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < channels; ++c) dst[std::ptrdiff_t(i) * channels + c] = src[c][i];
}
void store_strided_row(const uint8_t* src, int step, int offset, int n, uint8_t* dst) {
  for (int i = 0; i < n; ++i) dst[std::ptrdiff_t(i) * step + offset] = src[i];
}
void store_strided_row_f32(const float* src, int step, int offset, int n, uint8_t* dst) {
  for (int i = 0; i < n; ++i)
    dst[std::ptrdiff_t(i) * step + offset] = uint8_t(std::nearbyint(std::min(std::max(src[i], 0.0f), 255.0f)));
}
}  // namespace reference

}  // namespace engine
}  // namespace rt_resample
#endif  // HWY_ONCE
