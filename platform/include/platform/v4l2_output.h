// V4L2 output sink: writes processed frames to an output device (vivid's output, v4l2loopback) so
// other programs can consume the stream. mmap streaming in the working format when the device
// takes it (copied into the driver's buffer as it is), else converted: RGB24 / GREY frames by
// FrameEncoder to RGB24, BGR24, YUYV or GREY as before; BGR and YUV frames by FrameConverter
// (libyuv) to the first of YUYV, NV12, I420, RGB24, BGR24, GREY the device takes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "platform/frame_convert.h"
#include "platform/frame_decoder.h"
#include "platform/frame_sink.h"
#include "platform/v4l2_device.h"

namespace platform {

class V4L2Output : public FrameSink {
 public:
  explicit V4L2Output(std::string path, int buffers = 4, int timeout_ms = 2000);
  ~V4L2Output() override;
  using FrameSink::open;
  using FrameSink::write;
  void open(const FrameFormat& format, double fps) override;
  void write(const rt_resample::engine::ConstFrameView& frame, uint64_t sequence) override;
  // The format negotiated with the device (valid after open()).
  PixelFormat device_format() const { return chosen_; }
  void close() override;
  std::string describe() const override;
  uint64_t frames_written() const { return written_; }

 private:
  struct Buffer {
    void* start = nullptr;
    size_t length = 0;
  };
  std::string path_;
  int buffer_count_;
  int timeout_ms_;
  std::unique_ptr<V4L2Device> device_;
  std::vector<Buffer> buffers_;
  std::vector<uint8_t> staging_;
  enum class Mode { kDirect, kEncode, kConvert } mode_ = Mode::kDirect;
  FrameEncoder encoder_;
  FrameConverter converter_;
  PixelFormat chosen_ = PixelFormat::kRGB24;
  int queued_ = 0;   // buffers owned by the driver
  int next_free_ = 0;
  bool streaming_ = false;
  uint64_t written_ = 0;
  size_t bytes_per_line_ = 0;
  Size size_;
};

}  // namespace platform
