// The still-image harnesses (fuzz_png, fuzz_pnm, fuzz_pfm, fuzz_jpeg): platform::read_image_memory
// (the readers of read_image) over the input, which must start with the target's signature (the
// others' inputs are left to their own targets), then the contract of a successful read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "fuzz_support.h"
#include "platform/image_file.h"

namespace qiwarp_fuzz {

inline void fuzz_image(const uint8_t* data, size_t size, platform::SampleFormat expected_format) {
  platform::ReadLimits limits;
  limits.max_pixels = kFuzzMaxPixels;
  try {
    const platform::ImageFile im = platform::read_image_memory(data, size, "fuzz-input", limits);
    // PFM gives floats, the others 8 or 16-bit integers.
    FUZZ_CHECK((im.format == platform::SampleFormat::kF32) == (expected_format == platform::SampleFormat::kF32));
    FUZZ_CHECK(im.width() > 0 && im.height() > 0);
    FUZZ_CHECK((long long)im.width() * im.height() <= limits.max_pixels);
    FUZZ_CHECK(im.channels() >= 1 && im.channels() <= 4);
    const size_t n = size_t(im.width()) * im.height() * im.channels();
    switch (im.format) {
      case platform::SampleFormat::kU8: FUZZ_CHECK(im.u8.samples().size() == n); break;
      case platform::SampleFormat::kU16: FUZZ_CHECK(im.u16.samples().size() == n); break;
      case platform::SampleFormat::kF32: FUZZ_CHECK(im.f32.samples().size() == n); break;
    }
    platform::require_finite_samples(im, "fuzz-input");
  } catch (const std::runtime_error&) {
    // bad data: the documented outcome
  }
}

}  // namespace qiwarp_fuzz
