// The u8 <-> f32 conversion kernels against their scalar reference, on whichever Highway target
// the suite was started with (QIWARP_SIMD_TARGET), at lengths that hit every tail size.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "rt_resample/convert.h"

TEST_CASE("convert_u8_to_f32 is exact for every value and tail length") {
  for (size_t n = 0; n < 300; n += (n < 70 ? 1 : 37)) {
    std::vector<uint8_t> in(n);
    for (size_t i = 0; i < n; ++i) in[i] = static_cast<uint8_t>((i * 73 + 11) & 255);
    std::vector<float> got(n + 1, -1.0f), want(n + 1, -1.0f);
    rt_resample::convert_u8_to_f32(in.data(), got.data(), n);
    rt_resample::reference::convert_u8_to_f32(in.data(), want.data(), n);
    for (size_t i = 0; i < n; ++i) REQUIRE(got[i] == static_cast<float>(in[i]));
    CHECK(got == want);
    CHECK(got[n] == -1.0f);  // never writes past n
  }
}

TEST_CASE("convert_f32_to_u8 rounds half to even and saturates like the reference") {
  std::vector<float> in;
  for (float v = -3.0f; v <= 259.0f; v += 0.25f) in.push_back(v);
  in.push_back(1e9f);
  in.push_back(-1e9f);
  in.push_back(std::nextafter(0.5f, 1.0f));
  std::vector<uint8_t> got(in.size()), want(in.size());
  rt_resample::convert_f32_to_u8(in.data(), got.data(), in.size());
  rt_resample::reference::convert_f32_to_u8(in.data(), want.data(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    INFO("in = " << in[i]);
    REQUIRE(got[i] == want[i]);
  }
  // Independent expectations, not just agreement: ties go to even, ends saturate.
  auto one = [](float v) {
    uint8_t o = 0;
    rt_resample::convert_f32_to_u8(&v, &o, 1);
    return static_cast<int>(o);
  };
  CHECK(one(2.5f) == 2);
  CHECK(one(3.5f) == 4);
  CHECK(one(-0.75f) == 0);
  CHECK(one(255.4f) == 255);
  CHECK(one(1e9f) == 255);
  std::vector<float> ties(64, 6.5f);
  std::vector<uint8_t> out(64);
  rt_resample::convert_f32_to_u8(ties.data(), out.data(), ties.size());  // the SIMD body
  for (uint8_t o : out) CHECK(o == 6);
}
