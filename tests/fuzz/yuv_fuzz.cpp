// fuzz_yuv: platform::FrameDecoder on the uncompressed capture formats (RGB24, BGR24, YUYV, NV12,
// I420, YUV444, GREY, GREY16): the siting-aware chroma upsampling and BT.601 conversions of the
// RGB path, libyuv's YUV444 conversion and the passthrough views of the live path. Input: the
// header of decoder_fuzz.h, then the samples (padded with zeros or cut to the frame's size).
#include "decoder_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < qiwarp_fuzz::kDecoderHeader) return 0;
  static const platform::PixelFormat kFormats[] = {
      platform::PixelFormat::kRGB24, platform::PixelFormat::kBGR24, platform::PixelFormat::kYUYV,
      platform::PixelFormat::kNV12,  platform::PixelFormat::kI420,  platform::PixelFormat::kYUV444,
      platform::PixelFormat::kGREY,  platform::PixelFormat::kGREY16};
  qiwarp_fuzz::DecoderInput in = qiwarp_fuzz::decoder_input(data);
  const platform::PixelFormat format = kFormats[in.format_byte % 8];
  // Small frames keep the runs fast; the size still reaches every odd/even case.
  in.size.width = 1 + (in.size.width - 1) % 256;
  in.size.height = 1 + (in.size.height - 1) % 256;
  std::vector<uint8_t> samples(platform::packed_frame_bytes(format, in.size.width, in.size.height));
  const size_t n = std::min(samples.size(), size - qiwarp_fuzz::kDecoderHeader);
  std::copy(data + qiwarp_fuzz::kDecoderHeader, data + qiwarp_fuzz::kDecoderHeader + n,
            samples.begin());
  platform::Frame frame;
  frame.format = format;
  frame.width = in.size.width;
  frame.height = in.size.height;
  platform::set_packed_planes(frame, samples.data());
  frame.bytes_used = samples.size();
  qiwarp_fuzz::fuzz_decode(frame, in);
  return 0;
}
