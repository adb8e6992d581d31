// V4L2 capture source: streaming I/O with mmap'ed driver buffers (exported as DMABUF file
// descriptors when the driver supports VIDIOC_EXPBUF), format/size/rate negotiation, poll with a
// timeout, EINTR/EAGAIN handled, ENODEV reported as the device vanishing, buffers flagged
// V4L2_BUF_FLAG_ERROR skipped. Single-planar devices and multi-planar-API devices (formats stored
// in one memory plane) alike.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "platform/frame_source.h"
#include "platform/v4l2_device.h"

struct v4l2_buffer;  // <linux/videodev2.h>
struct v4l2_plane;

namespace platform {

class V4L2Capture : public FrameSource {
 public:
  V4L2Capture(std::string path, SourceRequest request);
  ~V4L2Capture() override;

  void configure() override;
  bool configured() const override { return device_ != nullptr; }
  void start() override;
  AcquireStatus acquire(Frame& frame, int timeout_ms) override;
  void release(const Frame& frame) override;
  void stop() override;
  PixelFormat format() const override { return format_; }
  Size size() const override { return size_; }
  std::string describe() const override;
  std::string notes() const override { return notes_; }
  // mmap buffers stay valid until queued again; one always stays with the driver.
  int holdable_frames() const override { return int(buffer_count_) - 1; }

  double fps() const { return fps_; }
  // Buffers dequeued but not delivered: flagged V4L2_BUF_FLAG_ERROR or shorter than a frame
  // (requeued, the stream goes on). Counted since construction.
  uint64_t skipped_frames() const { return skipped_.load(); }
  // The DMABUF fd of buffer i (-1 when the driver does not export).
  int dmabuf_fd(int index) const;
  // The open device (valid after start()): e.g. for controls.
  V4L2Device* device() { return device_.get(); }

 private:
  struct Buffer {
    void* start = nullptr;
    size_t length = 0;
    int dmabuf_fd = -1;
  };
  void negotiate();
  // A v4l2_buffer of this stream's type; the multi-planar API gets `planes` (one memory plane).
  void init_buffer(::v4l2_buffer& b, ::v4l2_plane* planes, uint32_t index = 0) const;
  void map_buffers();
  void unmap_buffers();

  std::string path_;
  SourceRequest request_;
  uint32_t buf_type_ = 1;  // V4L2_BUF_TYPE_VIDEO_CAPTURE, or _MPLANE for multi-planar-only devices
  bool mplane_ = false;
  std::unique_ptr<V4L2Device> device_;
  std::vector<Buffer> buffers_;
  PixelFormat format_ = PixelFormat::kRGB24;
  Size size_;
  size_t bytes_per_line_ = 0;
  double fps_ = 0;
  size_t buffer_count_ = 0;  // what the driver granted (kept for describe() after stop())
  bool streaming_ = false;
  bool dmabuf_exported_ = false;
  std::atomic<uint64_t> skipped_{0};  // written by acquire() (the capture thread)
  std::string notes_;
};

}  // namespace platform
