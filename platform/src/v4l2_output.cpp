#include "platform/v4l2_output.h"

#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace platform {

V4L2Output::V4L2Output(std::string path, int buffers, int timeout_ms)
    : path_(std::move(path)), buffer_count_(buffers), timeout_ms_(timeout_ms) {}

V4L2Output::~V4L2Output() {
  try {
    close();
  } catch (...) {
  }
}

namespace {
// Copies a frame into a driver buffer whose rows are bytes_per_line apart (chroma rows of NV12 the
// same, of I420 half of it, planes one after the other as V4L2's single-planar formats lay them).
void copy_into(const rt_resample::engine::ConstFrameView& f, uint8_t* dst, size_t bytes_per_line) {
  using EPF = rt_resample::engine::PixelFormat;
  const size_t w = size_t(f.width), h = size_t(f.height);
  auto plane = [](const uint8_t* s, std::ptrdiff_t ss, uint8_t* d, size_t ds, size_t row, size_t rows) {
    for (size_t y = 0; y < rows; ++y) std::memcpy(d + y * ds, s + std::ptrdiff_t(y) * ss, row);
  };
  switch (f.format) {
    case EPF::kNv12:
      plane(f.plane[0], f.stride[0], dst, bytes_per_line, w, h);
      plane(f.plane[1], f.stride[1], dst + bytes_per_line * h, bytes_per_line, w, h / 2);
      break;
    case EPF::kI420: {
      uint8_t* u = dst + bytes_per_line * h;
      uint8_t* v = u + bytes_per_line / 2 * (h / 2);
      plane(f.plane[0], f.stride[0], dst, bytes_per_line, w, h);
      plane(f.plane[1], f.stride[1], u, bytes_per_line / 2, w / 2, h / 2);
      plane(f.plane[2], f.stride[2], v, bytes_per_line / 2, w / 2, h / 2);
      break;
    }
    default:
      plane(f.plane[0], f.stride[0], dst, bytes_per_line, packed_frame_bytes(*platform_format(f.format), f.width, 1), h);
      break;
  }
}
size_t frame_bytes_in_buffer(PixelFormat f, size_t bytes_per_line, int height) {
  const size_t h = size_t(height);
  if (f == PixelFormat::kNV12 || f == PixelFormat::kI420) return bytes_per_line * h + bytes_per_line * (h / 2);
  return bytes_per_line * h;
}
}  // namespace

void V4L2Output::open(const FrameFormat& frame_format, double fps) {
  using EPF = rt_resample::engine::PixelFormat;
  const std::optional<PixelFormat> own = platform_format(frame_format.format);
  const bool image = frame_format.format == EPF::kRgb24 || frame_format.format == EPF::kGray8;
  if (!own) throw SinkError(path_ + ": cannot write " + to_string(frame_format) + " frames");
  const ImageFormat format{frame_format.width, frame_format.height, frame_format.format == EPF::kGray8 ? 1 : 3};
  try {
    device_ = std::make_unique<V4L2Device>(path_);
  } catch (const SourceError& e) {
    throw SinkError(e.what());
  }
  V4L2Device& dev = *device_;
  auto fail = [&](const std::string& what) {
    const int err = errno;
    throw SinkError(path_ + ": " + what + ": " + std::strerror(err) +
                    (err == EBUSY ? " (the device is busy)" : err == ENODEV ? " (the device went away)" : ""));
  };
  if (!dev.can_output() || (dev.multiplanar() && !(dev.capabilities() & V4L2_CAP_VIDEO_OUTPUT)))
    throw SinkError(path_ + " (" + dev.card() + ") is not a single-planar V4L2 video output device");
  // Prefer the working format itself; convert when the device wants another.
  std::vector<PixelFormat> order = format.channels == 1
      ? std::vector<PixelFormat>{PixelFormat::kGREY, PixelFormat::kYUYV, PixelFormat::kRGB24}
      : std::vector<PixelFormat>{PixelFormat::kRGB24, PixelFormat::kBGR24, PixelFormat::kYUYV, PixelFormat::kGREY};
  if (frame_format.format == EPF::kGray16)
    order = {PixelFormat::kGREY16, PixelFormat::kGREY};
  else if (!image)
    order = {*own, PixelFormat::kYUYV, PixelFormat::kNV12, PixelFormat::kI420, PixelFormat::kRGB24, PixelFormat::kBGR24,
             PixelFormat::kGREY};
  const auto offered = dev.enumerate_formats(V4L2_BUF_TYPE_VIDEO_OUTPUT);
  std::optional<PixelFormat> chosen;
  for (PixelFormat f : order) {
    for (const auto& o : offered)
      if (o.fourcc == fourcc_of(f)) chosen = f;
    if (chosen) break;
  }
  if (!chosen)
    throw SinkError(path_ + (image ? " takes none of RGB3, BGR3, YUYV, GREY"
                             : frame_format.format == EPF::kGray16 ? " takes neither Y16 nor GREY"
                                                                    : " takes none of YUYV, NV12, YU12, RGB3, BGR3, GREY"));
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  if (dev.xioctl(VIDIOC_G_FMT, &fmt) < 0) fail("VIDIOC_G_FMT");
  fmt.fmt.pix.width = uint32_t(format.width);
  fmt.fmt.pix.height = uint32_t(format.height);
  fmt.fmt.pix.pixelformat = fourcc_of(*chosen);
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  fmt.fmt.pix.bytesperline = 0;
  if (dev.xioctl(VIDIOC_S_FMT, &fmt) < 0) fail("VIDIOC_S_FMT");
  if (int(fmt.fmt.pix.width) != format.width || int(fmt.fmt.pix.height) != format.height ||
      fmt.fmt.pix.pixelformat != fourcc_of(*chosen))
    throw SinkError(path_ + " refuses " + std::to_string(format.width) + "x" + std::to_string(format.height) + " " +
                    pixel_format_name(*chosen) + " (it offers " + std::to_string(fmt.fmt.pix.width) + "x" +
                    std::to_string(fmt.fmt.pix.height) + " " + fourcc_string(fmt.fmt.pix.pixelformat) + ")");
  size_ = {format.width, format.height};
  const bool planar = *chosen == PixelFormat::kNV12 || *chosen == PixelFormat::kI420;
  bytes_per_line_ = fmt.fmt.pix.bytesperline ? fmt.fmt.pix.bytesperline
                                              : planar ? size_t(format.width) : packed_frame_bytes(*chosen, format.width, 1);
  chosen_ = *chosen;
  try {
    if (*chosen == *own) {  // as processed (for RGB24 / GREY the same bytes the encoder made)
      mode_ = Mode::kDirect;
      staging_.clear();
    } else if (image) {
      mode_ = Mode::kEncode;
      encoder_.prepare(format, *chosen);
      staging_.assign(encoder_.frame_bytes(), 0);
    } else {
      mode_ = Mode::kConvert;
      converter_.prepare(frame_format, *engine_format(*chosen));
      staging_.assign(packed_frame_bytes(*chosen, format.width, format.height), 0);
    }
  } catch (const std::exception& e) {
    throw SinkError(path_ + ": " + e.what());
  }
  if (fps > 0) {
    v4l2_streamparm parm{};
    parm.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    parm.parm.output.timeperframe.numerator = 1000;
    parm.parm.output.timeperframe.denominator = uint32_t(std::lround(fps * 1000));
    dev.xioctl(VIDIOC_S_PARM, &parm);  // advisory: many output devices ignore it
  }
  v4l2_requestbuffers req{};
  req.count = uint32_t(std::max(2, buffer_count_));
  req.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  req.memory = V4L2_MEMORY_MMAP;
  if (dev.xioctl(VIDIOC_REQBUFS, &req) < 0) fail("VIDIOC_REQBUFS");
  if (req.count < 2) throw SinkError(path_ + ": the driver granted fewer than 2 buffers");
  buffers_.resize(req.count);
  for (uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    if (dev.xioctl(VIDIOC_QUERYBUF, &b) < 0) fail("VIDIOC_QUERYBUF");
    void* p = mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, dev.fd(), b.m.offset);
    if (p == MAP_FAILED) fail("mmap");
    buffers_[i] = {p, b.length};
    if (b.length < frame_bytes_in_buffer(*chosen, bytes_per_line_, format.height))
      throw SinkError(path_ + ": output buffers are smaller than a frame");
  }
  next_free_ = 0;
  queued_ = 0;
}

void V4L2Output::write(const rt_resample::engine::ConstFrameView& frame, uint64_t sequence) {
  V4L2Device& dev = *device_;
  auto fail = [&](const std::string& what) {
    const int err = errno;
    throw SinkError(path_ + ": " + what + ": " + std::strerror(err) + (err == ENODEV ? " (the device went away)" : ""));
  };
  int index;
  if (next_free_ < int(buffers_.size())) {
    index = next_free_++;  // buffers never queued yet
  } else {
    // Wait for the driver to hand a displayed buffer back.
    pollfd p{dev.fd(), POLLOUT, 0};
    int r;
    do {
      r = ::poll(&p, 1, timeout_ms_);
    } while (r < 0 && errno == EINTR);
    if (r < 0) fail("poll");
    if (r == 0) throw SinkError(path_ + ": the output device took no frame for " + std::to_string(timeout_ms_) + " ms (stuck)");
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    b.memory = V4L2_MEMORY_MMAP;
    while (dev.xioctl(VIDIOC_DQBUF, &b) < 0) {
      if (errno != EAGAIN) fail("VIDIOC_DQBUF");
      do {
        r = ::poll(&p, 1, timeout_ms_);
      } while (r < 0 && errno == EINTR);
      if (r <= 0) throw SinkError(path_ + ": the output device returned no buffer (stuck)");
    }
    --queued_;
    index = int(b.index);
  }
  auto* dst = static_cast<uint8_t*>(buffers_[size_t(index)].start);
  switch (mode_) {
    case Mode::kDirect: copy_into(frame, dst, bytes_per_line_); break;
    case Mode::kEncode: {
      encoder_.encode(image_of(frame), staging_.data());
      const size_t row = packed_frame_bytes(encoder_.format(), size_.width, 1);
      for (int y = 0; y < size_.height; ++y) std::memcpy(dst + y * bytes_per_line_, staging_.data() + y * row, row);
      break;
    }
    case Mode::kConvert: {
      const auto f = *engine_format(chosen_);
      const rt_resample::engine::FrameView staged =
          rt_resample::engine::packed_frame(f, size_.width, size_.height, staging_.data());
      converter_.convert(frame, staged);
      copy_into(rt_resample::engine::as_const(staged), dst, bytes_per_line_);
      break;
    }
  }
  v4l2_buffer b{};
  b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  b.memory = V4L2_MEMORY_MMAP;
  b.index = uint32_t(index);
  b.bytesused = uint32_t(frame_bytes_in_buffer(chosen_, bytes_per_line_, size_.height));
  b.field = V4L2_FIELD_NONE;
  b.sequence = uint32_t(sequence);
  if (dev.xioctl(VIDIOC_QBUF, &b) < 0) fail("VIDIOC_QBUF");
  ++queued_;
  if (!streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    if (dev.xioctl(VIDIOC_STREAMON, &type) < 0) fail("VIDIOC_STREAMON");
    streaming_ = true;
  }
  ++written_;
}

void V4L2Output::close() {
  if (!device_) return;
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    device_->xioctl(VIDIOC_STREAMOFF, &type);
    streaming_ = false;
  }
  for (auto& b : buffers_)
    if (b.start) munmap(b.start, b.length);
  buffers_.clear();
  v4l2_requestbuffers req{};
  req.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  req.memory = V4L2_MEMORY_MMAP;
  device_->xioctl(VIDIOC_REQBUFS, &req);
  device_.reset();
}

std::string V4L2Output::describe() const {
  std::string s = "v4l2:" + path_;
  if (device_) {
    s += " (" + device_->card() + ") " + to_string(size_) + " " + pixel_format_name(chosen_);
    s += mode_ == Mode::kDirect ? " (as processed)" : " (converted)";
  }
  return s;
}

}  // namespace platform
