// An open V4L2 device node (RAII: closed on destruction) and the small helpers every V4L2 class
// shares: ioctl retried on EINTR, capability query, format enumeration, control lookup by name.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "platform/frame_source.h"
#include "platform/pixel_format.h"

namespace platform {

// V4L2 fourcc of a format (RGB3, BGR3, YUYV, NV12, YU12, GREY, MJPG); 0 when V4L2 has none.
uint32_t fourcc_of(PixelFormat format);
// The format of a fourcc (JPEG maps to kMJPEG), or nothing.
std::optional<PixelFormat> from_v4l2_fourcc(uint32_t fourcc);
std::string fourcc_string(uint32_t fourcc);

struct V4L2FrameSize {
  Size size;
  std::vector<double> fps;  // discrete rates offered at this size (empty: unknown / continuous)
};
struct V4L2FormatInfo {
  uint32_t fourcc = 0;
  std::string description;
  std::vector<V4L2FrameSize> sizes;  // discrete sizes, or the stepwise range's min and max
  bool stepwise = false;
};

class V4L2Device {
 public:
  // Opens the node non-blocking. Throws SourceError kNoDevice (ENOENT/ENODEV/ENXIO), kBusy (EBUSY)
  // or kIo.
  explicit V4L2Device(const std::string& path);
  ~V4L2Device();
  V4L2Device(const V4L2Device&) = delete;
  V4L2Device& operator=(const V4L2Device&) = delete;

  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  const std::string& card() const { return card_; }
  const std::string& driver() const { return driver_; }
  uint32_t capabilities() const { return caps_; }  // the node's device_caps
  bool can_capture() const;
  bool can_output() const;
  bool multiplanar() const;

  // ioctl retried while it fails with EINTR; returns 0 or -1 with errno set.
  int xioctl(unsigned long request, void* arg) const;
  // Throws SourceError with the right kind for errno (ENODEV: kVanished, EBUSY: kBusy) and a hint
  // for the errors a user meets (ENODEV: the device went away, EBUSY, EIO).
  [[noreturn]] void fail(const std::string& what) const;

  // Formats offered for a buffer type (V4L2_BUF_TYPE_VIDEO_CAPTURE / _OUTPUT), with sizes and rates.
  std::vector<V4L2FormatInfo> enumerate_formats(uint32_t buf_type) const;

  // The names of the controls the device offers (VIDIOC_QUERYCTRL), in the driver's order.
  std::vector<std::string> control_names() const;
  // Control id by its name (e.g. vivid's "Disconnect"), nothing when the device has none.
  std::optional<uint32_t> find_control(const std::string& name) const;
  // Sets an integer/boolean/button control. Throws SourceError.
  void set_control(uint32_t id, int64_t value) const;

 private:
  std::string path_, card_, driver_;
  uint32_t caps_ = 0;
  int fd_ = -1;
};

// Every /dev/video* node with its card name, capabilities and formats, as --list-devices prints.
std::string describe_v4l2_devices();

// Paths of /dev/video* nodes that capture (or output), sorted.
std::vector<std::string> find_v4l2_nodes(bool capture);

}  // namespace platform
