// fuzz_mjpeg: platform::FrameDecoder on MJPEG frames (the header check mjpeg_subsampling, the
// 4:2:0 / 4:2:2 / 4:4:4 / grey / other subsampling paths into I420 or RGB). Input: the header of
// decoder_fuzz.h (the stream's negotiated size and options), then one JPEG frame.
#include "decoder_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < qiwarp_fuzz::kDecoderHeader) return 0;
  const qiwarp_fuzz::DecoderInput in = qiwarp_fuzz::decoder_input(data);
  // The frame in a buffer of its own length, as a capture buffer holds it (ASan sees overreads).
  const std::vector<uint8_t> jpeg(data + qiwarp_fuzz::kDecoderHeader, data + size);
  platform::Frame frame;
  frame.format = platform::PixelFormat::kMJPEG;
  frame.width = in.size.width;
  frame.height = in.size.height;
  frame.plane[0] = jpeg.data();
  frame.bytes_used = jpeg.size();
  qiwarp_fuzz::fuzz_decode(frame, in);
  return 0;
}
