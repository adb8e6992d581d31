#include "rt_resample/convert.h"

#include <algorithm>
#include <cmath>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/convert.cpp"  // relative to rt_resample/, an include dir
#include <hwy/foreach_target.h>            // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace rt_resample {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void ConvertU8ToF32(const uint8_t* HWY_RESTRICT in, float* HWY_RESTRICT out, size_t n) {
  const hn::ScalableTag<float> df;
  const hn::Rebind<uint8_t, decltype(df)> du8;  // one u8 per float lane
  const hn::Rebind<int32_t, decltype(df)> di32;
  const size_t N = hn::Lanes(df);
  size_t i = 0;
  for (; i + N <= n; i += N) {
    const auto v = hn::PromoteTo(di32, hn::LoadU(du8, in + i));
    hn::StoreU(hn::ConvertTo(df, v), df, out + i);
  }
  for (; i < n; ++i) out[i] = static_cast<float>(in[i]);
}

void ConvertF32ToU8(const float* HWY_RESTRICT in, uint8_t* HWY_RESTRICT out, size_t n) {
  const hn::ScalableTag<float> df;
  const hn::Rebind<uint8_t, decltype(df)> du8;
  const size_t N = hn::Lanes(df);
  const auto lo = hn::Zero(df);
  const auto hi = hn::Set(df, 255.0f);
  size_t i = 0;
  for (; i + N <= n; i += N) {
    // Clamp in float first so NearestInt never sees an out-of-range value.
    const auto v = hn::Min(hn::Max(hn::LoadU(df, in + i), lo), hi);
    hn::StoreU(hn::DemoteTo(du8, hn::NearestInt(v)), du8, out + i);
  }
  for (; i < n; ++i) {
    out[i] = static_cast<uint8_t>(std::nearbyint(std::min(std::max(in[i], 0.0f), 255.0f)));
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace rt_resample
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace rt_resample {

HWY_EXPORT(ConvertU8ToF32);
HWY_EXPORT(ConvertF32ToU8);

void convert_u8_to_f32(const uint8_t* in, float* out, size_t n) {
  HWY_DYNAMIC_DISPATCH(ConvertU8ToF32)(in, out, n);
}
void convert_f32_to_u8(const float* in, uint8_t* out, size_t n) {
  HWY_DYNAMIC_DISPATCH(ConvertF32ToU8)(in, out, n);
}

namespace reference {
void convert_u8_to_f32(const uint8_t* in, float* out, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = static_cast<float>(in[i]);
}
void convert_f32_to_u8(const float* in, uint8_t* out, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    // nearbyint follows the default rounding mode: round half to even, as the SIMD NearestInt.
    out[i] = static_cast<uint8_t>(std::nearbyint(std::min(std::max(in[i], 0.0f), 255.0f)));
  }
}
}  // namespace reference

}  // namespace rt_resample
#endif  // HWY_ONCE
