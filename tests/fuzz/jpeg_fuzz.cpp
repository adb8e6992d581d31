// fuzz_jpeg: the JPEG reader (libturbojpeg with TJFLAG_STOPONWARNING | TJFLAG_LIMITSCANS, the
// size and pixel limits, CMYK refused).
#include "image_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3 || data[0] != 0xFF || data[1] != 0xD8 || data[2] != 0xFF) return 0;
  qiwarp_fuzz::fuzz_image(data, size, platform::SampleFormat::kU8);
  return 0;
}
