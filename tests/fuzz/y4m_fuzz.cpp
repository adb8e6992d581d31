// fuzz_y4m: the Y4M file source (platform::Y4MSource: the header line, Y4MHeader::parse, the
// FRAME markers and frame data), read to its end once and then looping for a few frames. The
// source takes a path only, so the input is written to a temporary file (fuzz_support.h).
#include <stdexcept>

#include "fuzz_support.h"
#include "platform/y4m.h"

namespace {

void read_frames(const std::string& path, bool loop) {
  platform::SourceRequest request;
  request.max_pixels = qiwarp_fuzz::kFuzzMaxPixels;
  platform::Y4MSource source(path, request, loop);
  try {
    source.start();
    const size_t frame_bytes =
        platform::packed_frame_bytes(source.format(), source.size().width, source.size().height);
    // Looping repeats the file forever: a few frames show the rewind works.
    for (int n = 0; n < (loop ? 5 : 1 << 20); ++n) {
      platform::Frame frame;
      const platform::AcquireStatus s = source.acquire(frame, 1000);
      if (s != platform::AcquireStatus::kFrame) {
        FUZZ_CHECK(s == platform::AcquireStatus::kEnd);  // unpaced: never a timeout
        break;
      }
      FUZZ_CHECK(frame.width == source.size().width && frame.height == source.size().height);
      FUZZ_CHECK(frame.bytes_used == frame_bytes);
      // Touch every byte of the frame (ASan checks the buffer really is that large).
      unsigned sum = 0;
      for (size_t i = 0; i < frame.bytes_used; ++i) sum += frame.plane[0][i];
      (void)sum;
      source.release(frame);
    }
  } catch (const platform::SourceError&) {
    // bad data: the documented outcome
  }
  source.stop();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = qiwarp_fuzz::write_temp_file("input.y4m", data, size);
  read_frames(path, false);
  read_frames(path, true);
  // The header parser alone, on the first line (whatever follows it).
  const std::string text(reinterpret_cast<const char*>(data), std::min<size_t>(size, 1024));
  try {
    const platform::Y4MHeader h = platform::Y4MHeader::parse(text.substr(0, text.find('\n')));
    FUZZ_CHECK(h.size.width > 0 && h.size.height > 0 && h.size.width <= 16384 &&
               h.size.height <= 16384);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
