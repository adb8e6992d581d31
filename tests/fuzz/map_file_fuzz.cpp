// fuzz_map_file: rt_resample::read_map_file (--remap): a (H, W, 2) .npy, a 3-channel PFM, or two
// single-channel files X,Y (.npy or PFM each). The reader takes paths only, so the input is
// written to temporary files (fuzz_support.h). Input: one mode byte, then
//   mode % 3 == 0: a single file, .npy when bit 2 of mode is clear, else .pfm;
//   mode % 3 == 1: the same, then a second time as X,Y of two copies (a mismatched-channel pair);
//   mode % 3 == 2: X,Y: two bytes (little-endian) give X's length, X, then Y; bits 2 and 3 of
//                  mode choose .npy or .pfm for X and Y.
#include <stdexcept>
#include <string>

#include "fuzz_support.h"
#include "rt_resample/map_file.h"

namespace {

void read_and_check(const std::string& arg) {
  try {
    const rt_resample::CoordMap map = rt_resample::read_map_file(arg);
    FUZZ_CHECK(map.width > 0 && map.height > 0);
    FUZZ_CHECK(map.x.size() == size_t(map.width) * size_t(map.height));
    FUZZ_CHECK(map.y.size() == map.x.size());
  } catch (const std::runtime_error&) {
    // bad data: the documented outcome
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const unsigned mode = data[0];
  ++data, --size;
  const char* ext_a = (mode & 4) ? "pfm" : "npy";
  const char* ext_b = (mode & 8) ? "pfm" : "npy";
  if (mode % 3 != 2) {
    const std::string a = qiwarp_fuzz::write_temp_file(std::string("a.") + ext_a, data, size);
    read_and_check(a);
    if (mode % 3 == 1) {
      const std::string b = qiwarp_fuzz::write_temp_file(std::string("b.") + ext_a, data, size);
      read_and_check(a + "," + b);
    }
    return 0;
  }
  if (size < 2) return 0;
  const size_t len_x = std::min<size_t>(size - 2, size_t(data[0]) | size_t(data[1]) << 8);
  const std::string a = qiwarp_fuzz::write_temp_file(std::string("a.") + ext_a, data + 2, len_x);
  const std::string b =
      qiwarp_fuzz::write_temp_file(std::string("b.") + ext_b, data + 2 + len_x, size - 2 - len_x);
  read_and_check(a + "," + b);
  return 0;
}
