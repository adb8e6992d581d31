// Pixel formats the platform captures, converts and emits, and the working images the processing
// stage sees.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "rt_resample/engine/pixel_format.h"
#include "rt_resample/image.h"

namespace platform {

// Capture / output formats. Memory layouts (V4L2 spelling in brackets):
//   kRGB24 R,G,B bytes [RGB3]; kBGR24 B,G,R bytes [BGR3] (libcamera's formats::RGB888);
//   kYUYV  Y0 U Y1 V, 4:2:2 [YUYV]; kNV12 Y plane then interleaved U,V 4:2:0 [NV12];
//   kI420  Y, U, V planes 4:2:0 [YU12, Y4M 420]; kYUV444 Y, U, V planes [Y4M 444];
//   kGREY  8-bit luma [GREY]; kMJPEG one JPEG image per frame [MJPG, JPEG];
//   kGREY16 16-bit luma, native-endian uint16 [Y16, Y4M mono16, 16-bit PNG/PGM].
// New formats are appended.
enum class PixelFormat { kRGB24, kBGR24, kYUYV, kNV12, kI420, kYUV444, kGREY, kMJPEG, kGREY16 };

// Lower-case name as the command line spells it ("rgb24", "yuyv", "nv12", "grey", "mjpeg", ...).
const char* pixel_format_name(PixelFormat format);
// Accepts the names above in any case (plus "gray", "gray8" / "grey8" as the engine spells it, "mjpg",
// "yu12", "rgb3").
std::optional<PixelFormat> parse_pixel_format(std::string_view name);

// 1 for kGREY and kGREY16, 3 for everything else: the channel count of the 8-bit image the RGB
// path (FrameDecoder::prepare/decode) decodes a format to.
int working_channels(PixelFormat format);

// Bytes of one tightly packed frame (0 for kMJPEG, whose size varies).
size_t packed_frame_bytes(PixelFormat format, int width, int height);

// Where the 4:2:0 chroma samples sit relative to luma (only 4:2:0 formats use it; 4:2:2 YUYV is
// always co-sited horizontally, as V4L2 and BT.601 define it).
enum class ChromaSiting {
  kMpeg2,    // co-sited horizontally, centred vertically (MPEG-2, H.264 default; V4L2 NV12)
  kCenter,   // centred both ways (JPEG / MPEG-1)
  kTopLeft,  // co-sited both ways (BT.2020 / "DV")
};
const char* chroma_siting_name(ChromaSiting siting);
std::optional<ChromaSiting> parse_chroma_siting(std::string_view name);

// Y'CbCr quantisation: the matrix is BT.601 (what V4L2 uses for SDTV and webcams).
enum class YuvRange { kLimited, kFull };

// Width x height, parsed from "WxH".
struct Size {
  int width = 0;
  int height = 0;
  bool operator==(const Size& o) const { return width == o.width && height == o.height; }
  bool operator!=(const Size& o) const { return !(*this == o); }
};
std::optional<Size> parse_size(std::string_view text);
std::string to_string(Size size);

// The frame the processing stage reads and writes and the sink receives: an engine pixel format
// (rt_resample/engine/pixel_format.h) at a size. YUV formats say how their samples are quantised
// (a sink converting to RGB needs it; decoded JPEG is full range).
struct FrameFormat {
  rt_resample::engine::PixelFormat format = rt_resample::engine::PixelFormat::kRgb24;
  int width = 0;
  int height = 0;
  YuvRange range = YuvRange::kLimited;
  bool operator==(const FrameFormat& o) const {
    return format == o.format && width == o.width && height == o.height && range == o.range;
  }
  bool operator!=(const FrameFormat& o) const { return !(*this == o); }
};
// "1280x720 i420".
std::string to_string(const FrameFormat& f);

// The engine format a capture format is warped in as it is (a view of the captured buffer): RGB24,
// BGR24, YUYV, NV12, I420, GREY, GREY16 (gray16). Empty for the formats that need a decode
// (YUV444, MJPEG).
std::optional<rt_resample::engine::PixelFormat> engine_format(PixelFormat format);
// The capture/output format of an engine format (empty for RGBA32 and GRAYF32, which the
// platform's devices and files do not carry).
std::optional<PixelFormat> platform_format(rt_resample::engine::PixelFormat format);

// The interleaved 8-bit image of the ImageView adapters (FrameProcessor / FrameSink for RGB24 or
// GREY frames, FrameDecoder's RGB decode): RGB (3 channels) or grey (1).
struct ImageFormat {
  int width = 0;
  int height = 0;
  int channels = 3;
  bool operator==(const ImageFormat& o) const {
    return width == o.width && height == o.height && channels == o.channels;
  }
};

// Between interleaved 8-bit images and engine frames: 1 channel is kGray8, 3 channels kRgb24
// (throws std::invalid_argument for other channel counts or a non-interleaved view).
FrameFormat frame_format_of(const ImageFormat& image);
rt_resample::engine::ConstFrameView frame_of(rt_resample::ImageView<const uint8_t> image);
rt_resample::engine::FrameView frame_of(rt_resample::ImageView<uint8_t> image);
// kGray8 / kRgb24 / kBgr24 frames as images (1 or 3 channels); throws for the other formats.
ImageFormat image_format_of(const FrameFormat& frame);
rt_resample::ImageView<const uint8_t> image_of(const rt_resample::engine::ConstFrameView& frame);

}  // namespace platform
