// V4L2 output sink: writes processed frames to an output device (vivid's output, v4l2loopback) so
// other programs can consume the stream. mmap streaming; RGB24 when the device takes it, else
// BGR24, YUYV or GREY (converted).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "platform/frame_decoder.h"
#include "platform/frame_sink.h"
#include "platform/v4l2_device.h"

namespace platform {

class V4L2Output : public FrameSink {
 public:
  explicit V4L2Output(std::string path, int buffers = 4, int timeout_ms = 2000);
  ~V4L2Output() override;
  void open(const ImageFormat& format, double fps) override;
  void write(rt_resample::ImageView<const uint8_t> image, uint64_t sequence) override;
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
  FrameEncoder encoder_;
  int queued_ = 0;   // buffers owned by the driver
  int next_free_ = 0;
  bool streaming_ = false;
  uint64_t written_ = 0;
  size_t bytes_per_line_ = 0;
  Size size_;
};

}  // namespace platform
