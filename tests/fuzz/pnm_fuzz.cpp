// fuzz_pnm: the binary PGM/PPM reader (P5/P6, 8 and 16 bit; header tokens, comments, maxval).
#include "image_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2 || data[0] != 'P' || (data[1] != '5' && data[1] != '6')) return 0;
  qiwarp_fuzz::fuzz_image(data, size, platform::SampleFormat::kU8);
  return 0;
}
