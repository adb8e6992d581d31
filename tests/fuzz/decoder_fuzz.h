// The frame-decoder harnesses (fuzz_mjpeg, fuzz_yuv): platform::FrameDecoder on one captured
// frame, through both of its paths: prepare() + decode() into the RGB working image, and
// prepare_working() + decode() into the engine's working frame (or view() for passthrough
// formats). Input: 6 header bytes, then the frame's bytes:
//   0-1  width - 1 (little-endian, mod 1024)    2-3  height - 1 (mod 1024)
//   4    bits 0-1: chroma siting (MPEG-2, centre, top-left), bit 2: full range
//   5    the pixel format (fuzz_yuv; fuzz_mjpeg ignores it)
// What a V4L2 device hands over: a YUV frame always has its format's size (the capture checks
// bytes_used), so fuzz_yuv pads or cuts the bytes to it; an MJPEG frame has any length.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "fuzz_support.h"
#include "platform/frame_decoder.h"
#include "rt_resample/engine/pixel_format.h"

namespace qiwarp_fuzz {

constexpr size_t kDecoderHeader = 6;

struct DecoderInput {
  platform::Size size;
  platform::YuvOptions options;
  unsigned format_byte = 0;
};

inline DecoderInput decoder_input(const uint8_t* d) {
  DecoderInput in;
  in.size.width = 1 + int((d[0] | d[1] << 8) % 1024);
  in.size.height = 1 + int((d[2] | d[3] << 8) % 1024);
  static const platform::ChromaSiting kSitings[] = {platform::ChromaSiting::kMpeg2, platform::ChromaSiting::kCenter,
                                                    platform::ChromaSiting::kTopLeft};
  in.options.siting = kSitings[(d[4] & 3) % 3];
  in.options.range = (d[4] & 4) ? platform::YuvRange::kFull : platform::YuvRange::kLimited;
  in.format_byte = d[5];
  return in;
}

// Decodes `frame` (of format / size) both ways. prepare*() refusing the size (odd sizes for
// 4:2:x formats: std::invalid_argument) and a corrupt MJPEG frame (std::runtime_error) are the
// documented errors.
inline void fuzz_decode(const platform::Frame& frame, const DecoderInput& in) {
  platform::FrameDecoder decoder;
  try {
    decoder.prepare(frame.format, in.size, in.options);
    const platform::ImageFormat out = decoder.output_format();
    FUZZ_CHECK(out.width == in.size.width && out.height == in.size.height);
    rt_resample::Image<uint8_t> rgb(out.width, out.height, out.channels);
    decoder.decode(frame, rgb.view());
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  try {
    decoder.prepare_working(frame.format, in.size, in.options);
    const platform::FrameFormat& work = decoder.working_format();
    FUZZ_CHECK(work.width == in.size.width && work.height == in.size.height);
    if (decoder.passthrough()) {
      const rt_resample::engine::ConstFrameView v = platform::FrameDecoder::view(frame);
      FUZZ_CHECK(v.width == frame.width && v.plane[0] == frame.plane[0]);
    } else {
      std::vector<uint8_t> buffer(rt_resample::engine::packed_frame_bytes(work.format, work.width, work.height));
      decoder.decode(frame, rt_resample::engine::packed_frame(work.format, work.width, work.height, buffer.data()));
    }
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
}

}  // namespace qiwarp_fuzz
