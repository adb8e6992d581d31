// Sample conversions between 8-bit frames and float working buffers.
//
// convert_u8_to_f32 / convert_f32_to_u8 are Highway kernels (dynamic dispatch over every compiled
// target); reference:: holds the scalar definitions they are tested against.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rt_resample {

// out[i] = in[i] exactly.
void convert_u8_to_f32(const uint8_t* in, float* out, size_t n);

// out[i] = clamp(round_half_even(in[i]), 0, 255). Inputs must be finite (NaN is unspecified).
void convert_f32_to_u8(const float* in, uint8_t* out, size_t n);

namespace reference {
void convert_u8_to_f32(const uint8_t* in, float* out, size_t n);
void convert_f32_to_u8(const float* in, uint8_t* out, size_t n);
}  // namespace reference

}  // namespace rt_resample
