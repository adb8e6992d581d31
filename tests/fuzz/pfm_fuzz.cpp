// fuzz_pfm: the PFM reader (Pf/PF, either byte order by the scale's sign; bottom row first).
#include "image_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2 || data[0] != 'P' || (data[1] != 'f' && data[1] != 'F')) return 0;
  qiwarp_fuzz::fuzz_image(data, size, platform::SampleFormat::kF32);
  return 0;
}
