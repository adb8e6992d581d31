// fuzz_map_file: rt_resample::read_map_memory (read_map_file, --remap, over files in memory): a
// (H, W, 2) .npy, a 3-channel PFM, or two single-channel files X,Y (.npy or PFM each). Input: one
// mode byte, then
//   mode % 3 == 0: a single file, .npy when bit 2 of mode is clear, else .pfm;
//   mode % 3 == 1: the same, then the file twice as X,Y (pairs of the wrong kind);
//   mode % 3 == 2: X,Y: two bytes (little-endian) give X's length, X, then Y; bits 2 and 3 of
//                  mode choose .npy or .pfm for X and Y.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "fuzz_support.h"
#include "rt_resample/map_file.h"

namespace {

void read_and_check(const std::string& arg, const rt_resample::MapFileBytes& files) {
  try {
    const rt_resample::CoordMap map = rt_resample::read_map_memory(arg, files);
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
  const char* text = reinterpret_cast<const char*>(data + 1);
  --size;
  const std::string a = (mode & 4) ? "a.pfm" : "a.npy", b = (mode & 8) ? "b.pfm" : "b.npy";
  if (mode % 3 != 2) {
    read_and_check(a, {{a, std::string(text, size)}});
    if (mode % 3 == 1) read_and_check(a + "," + a, {{a, std::string(text, size)}});
    return 0;
  }
  if (size < 2) return 0;
  const size_t len_x = std::min<size_t>(size - 2, size_t(data[1]) | size_t(data[2]) << 8);
  read_and_check(a + "," + b, {{a, std::string(text + 2, len_x)}, {b, std::string(text + 2 + len_x, size - 2 - len_x)}});
  return 0;
}
