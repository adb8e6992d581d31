// fuzz_png: the PNG reader (libpng with qiwarp's limits: pixel limit, zlib ratio, chunk size).
#include "image_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size < 8 || std::memcmp(data, kSignature, 8) != 0) return 0;
  qiwarp_fuzz::fuzz_image(data, size, platform::SampleFormat::kU8);
  return 0;
}
