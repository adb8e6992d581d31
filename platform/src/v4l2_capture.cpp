#include "platform/v4l2_capture.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace platform {

namespace {
// Which format to use when the one asked for is not offered: the closest in kind first (colour
// before grey, uncompressed before MJPEG), so the working image stays what the user expects.
std::vector<PixelFormat> substitutes(PixelFormat wanted) {
  if (wanted == PixelFormat::kGREY)
    return {PixelFormat::kGREY, PixelFormat::kYUYV, PixelFormat::kNV12, PixelFormat::kI420,
            PixelFormat::kRGB24, PixelFormat::kBGR24, PixelFormat::kMJPEG};
  return {wanted, PixelFormat::kRGB24, PixelFormat::kBGR24, PixelFormat::kYUYV, PixelFormat::kNV12,
          PixelFormat::kI420, PixelFormat::kMJPEG, PixelFormat::kGREY};
}

std::string fps_text(double fps) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", fps);
  return b;
}
}  // namespace

V4L2Capture::V4L2Capture(std::string path, SourceRequest request)
    : path_(std::move(path)), request_(request) {}

V4L2Capture::~V4L2Capture() { stop(); }

void V4L2Capture::negotiate() {
  V4L2Device& dev = *device_;
  if (!dev.can_capture())
    throw SourceError(SourceErrorKind::kUnsupported,
                      path_ + " (" + dev.card() + ") cannot stream video capture");
  // The single-planar API when the node has it, else the multi-planar one (SoC ISPs, vivid with
  // multiplanar=2); every format read here lives in one memory plane either way.
  mplane_ = !(dev.capabilities() & V4L2_CAP_VIDEO_CAPTURE);
  buf_type_ = mplane_ ? V4L2_BUF_TYPE_VIDEO_CAPTURE_MPLANE : V4L2_BUF_TYPE_VIDEO_CAPTURE;
  const auto offered = dev.enumerate_formats(buf_type_);
  const PixelFormat wanted = request_.format.value_or(PixelFormat::kRGB24);
  std::optional<PixelFormat> chosen;
  for (PixelFormat f : substitutes(wanted)) {
    for (const auto& o : offered)
      if (from_v4l2_fourcc(o.fourcc) == f) {
        chosen = f;
        break;
      }
    if (chosen) break;
  }
  if (!chosen) {
    std::string have;
    for (const auto& o : offered) have += " " + fourcc_string(o.fourcc);
    throw SourceError(SourceErrorKind::kUnsupported,
                      path_ + " offers none of the formats rt-camera reads (it has:" + have +
                          "; supported: RGB3 BGR3 YUYV NV12 YU12 GREY MJPG)");
  }
  if (*chosen != wanted)
    notes_ += std::string("requested ") + pixel_format_name(wanted) + ", which " + path_ +
              " does not offer: using " + pixel_format_name(*chosen) + "; ";

  v4l2_format fmt{};
  fmt.type = buf_type_;
  if (dev.xioctl(VIDIOC_G_FMT, &fmt) < 0) dev.fail("VIDIOC_G_FMT");
  uint32_t width, height, fourcc, field, bytesperline, memory_planes = 1;
  if (mplane_) {
    auto& mp = fmt.fmt.pix_mp;
    if (request_.size.width > 0) {
      mp.width = uint32_t(request_.size.width);
      mp.height = uint32_t(request_.size.height);
    }
    mp.pixelformat = fourcc_of(*chosen);
    mp.field = V4L2_FIELD_NONE;
    mp.num_planes = 1;
    mp.plane_fmt[0].bytesperline = 0;  // the driver picks the pitch (see below)
    mp.plane_fmt[0].sizeimage = 0;
    if (dev.xioctl(VIDIOC_S_FMT, &fmt) < 0) dev.fail("VIDIOC_S_FMT");
    width = mp.width, height = mp.height, fourcc = mp.pixelformat, field = mp.field;
    bytesperline = mp.plane_fmt[0].bytesperline;
    memory_planes = mp.num_planes;
  } else {
    auto& sp = fmt.fmt.pix;
    if (request_.size.width > 0) {
      sp.width = uint32_t(request_.size.width);
      sp.height = uint32_t(request_.size.height);
    }
    sp.pixelformat = fourcc_of(*chosen);
    sp.field = V4L2_FIELD_NONE;
    // Let the driver pick the row pitch: the previous format's (kept by G_FMT) may be wider.
    sp.bytesperline = 0;
    sp.sizeimage = 0;
    if (dev.xioctl(VIDIOC_S_FMT, &fmt) < 0) dev.fail("VIDIOC_S_FMT");
    width = sp.width, height = sp.height, fourcc = sp.pixelformat, field = sp.field;
    bytesperline = sp.bytesperline;
  }
  const auto got = from_v4l2_fourcc(fourcc);
  if (!got)
    throw SourceError(SourceErrorKind::kUnsupported,
                      path_ + " answered the format request with " + fourcc_string(fourcc) +
                          ", which rt-camera cannot read");
  if (memory_planes != 1)
    throw SourceError(SourceErrorKind::kUnsupported,
                      path_ + " stores " + fourcc_string(fourcc) + " in " + std::to_string(memory_planes) +
                          " memory planes, which this source does not read");
  if (*got != *chosen)
    notes_ += std::string("the driver switched ") + pixel_format_name(*chosen) + " to " + pixel_format_name(*got) + "; ";
  if (field != V4L2_FIELD_NONE && field != V4L2_FIELD_ANY)
    throw SourceError(SourceErrorKind::kUnsupported, path_ + " delivers interlaced fields, which are not supported");
  format_ = *got;
  size_ = {int(width), int(height)};
  bytes_per_line_ = bytesperline;
  if (request_.size.width > 0 && size_ != request_.size)
    notes_ += "requested " + to_string(request_.size) + ", the device gives the nearest it has: " + to_string(size_) + "; ";
  if (bytes_per_line_ == 0) bytes_per_line_ = packed_frame_bytes(format_, size_.width, 1);

  v4l2_streamparm parm{};
  parm.type = buf_type_;
  if (request_.fps > 0) {
    parm.parm.capture.timeperframe.numerator = 1000;
    parm.parm.capture.timeperframe.denominator = uint32_t(std::lround(request_.fps * 1000));
    if (dev.xioctl(VIDIOC_S_PARM, &parm) < 0 && errno != ENOTTY && errno != EINVAL) dev.fail("VIDIOC_S_PARM");
  }
  parm = {};
  parm.type = buf_type_;
  if (dev.xioctl(VIDIOC_G_PARM, &parm) == 0 && parm.parm.capture.timeperframe.numerator)
    fps_ = double(parm.parm.capture.timeperframe.denominator) / parm.parm.capture.timeperframe.numerator;
  if (request_.fps > 0 && fps_ > 0 && std::fabs(fps_ - request_.fps) > 0.05)
    notes_ += "requested " + fps_text(request_.fps) + " fps, the device runs at " + fps_text(fps_) + " fps; ";
  if (!notes_.empty()) notes_.resize(notes_.size() - 2);
}

void V4L2Capture::init_buffer(v4l2_buffer& b, v4l2_plane* planes, uint32_t index) const {
  b = v4l2_buffer{};
  b.type = buf_type_;
  b.memory = V4L2_MEMORY_MMAP;
  b.index = index;
  if (mplane_) {
    std::memset(planes, 0, sizeof(v4l2_plane));
    b.m.planes = planes;
    b.length = 1;
  }
}

void V4L2Capture::map_buffers() {
  V4L2Device& dev = *device_;
  v4l2_requestbuffers req{};
  req.count = uint32_t(std::max(2, request_.buffers));
  req.type = buf_type_;
  req.memory = V4L2_MEMORY_MMAP;
  if (dev.xioctl(VIDIOC_REQBUFS, &req) < 0) dev.fail("VIDIOC_REQBUFS (mmap buffers)");
  if (req.count < 2)
    throw SourceError(SourceErrorKind::kIo, path_ + ": the driver granted only " + std::to_string(req.count) + " buffer(s)");
  buffers_.resize(req.count);
  buffer_count_ = req.count;
  for (uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b;
    v4l2_plane plane;
    init_buffer(b, &plane, i);
    if (dev.xioctl(VIDIOC_QUERYBUF, &b) < 0) dev.fail("VIDIOC_QUERYBUF");
    const size_t length = mplane_ ? plane.length : b.length;
    const off_t offset = mplane_ ? off_t(plane.m.mem_offset) : off_t(b.m.offset);
    void* p = mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, dev.fd(), offset);
    if (p == MAP_FAILED) dev.fail("mmap of buffer " + std::to_string(i));
    buffers_[i].start = p;
    buffers_[i].length = length;
    // DMABUF export lets a consumer (GPU, encoder, another V4L2 device) import the frame without
    // a copy; drivers without vb2 dma-buf support answer ENOTTY/EINVAL and that is fine.
    v4l2_exportbuffer e{};
    e.type = buf_type_;
    e.index = i;
    e.plane = 0;
    e.flags = O_CLOEXEC | O_RDONLY;
    if (dev.xioctl(VIDIOC_EXPBUF, &e) == 0) buffers_[i].dmabuf_fd = e.fd;
    dmabuf_exported_ = buffers_[0].dmabuf_fd >= 0;
  }
  for (uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b;
    v4l2_plane plane;
    init_buffer(b, &plane, i);
    if (dev.xioctl(VIDIOC_QBUF, &b) < 0) dev.fail("VIDIOC_QBUF");
  }
}

void V4L2Capture::unmap_buffers() {
  for (auto& b : buffers_) {
    if (b.dmabuf_fd >= 0) ::close(b.dmabuf_fd);
    if (b.start) munmap(b.start, b.length);
  }
  buffers_.clear();
  if (device_) {
    v4l2_requestbuffers req{};
    req.count = 0;
    req.type = buf_type_;
    req.memory = V4L2_MEMORY_MMAP;
    device_->xioctl(VIDIOC_REQBUFS, &req);  // may fail after ENODEV: nothing left to free then
  }
}

void V4L2Capture::configure() {
  stop();
  notes_.clear();
  device_ = std::make_unique<V4L2Device>(path_);
  try {
    negotiate();
    map_buffers();
  } catch (...) {
    stop();
    throw;
  }
}

void V4L2Capture::start() {
  if (!device_) configure();
  try {
    int type = int(buf_type_);
    if (device_->xioctl(VIDIOC_STREAMON, &type) < 0) device_->fail("VIDIOC_STREAMON");
    streaming_ = true;
  } catch (...) {
    stop();
    throw;
  }
}

AcquireStatus V4L2Capture::acquire(Frame& frame, int timeout_ms) {
  if (!streaming_) throw SourceError(SourceErrorKind::kIo, path_ + ": not streaming");
  V4L2Device& dev = *device_;
  pollfd p{dev.fd(), POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) {
    if (errno == EINTR) return AcquireStatus::kTimeout;  // the caller re-checks its deadline
    dev.fail("poll");
  }
  if (r == 0) return AcquireStatus::kTimeout;
  v4l2_buffer b;
  v4l2_plane plane;
  init_buffer(b, &plane);
  if (dev.xioctl(VIDIOC_DQBUF, &b) < 0) {
    if (errno == EAGAIN) return AcquireStatus::kTimeout;  // woken without a filled buffer
    const int err = errno;
    if (err != ENODEV && (p.revents & (POLLERR | POLLHUP))) {
      // Tell a vanished device from a driver error: a gone node fails every ioctl with ENODEV.
      v4l2_capability cap{};
      if (dev.xioctl(VIDIOC_QUERYCAP, &cap) < 0 && errno == ENODEV) dev.fail("VIDIOC_DQBUF");
    }
    errno = err;
    dev.fail("VIDIOC_DQBUF");
  }
  if (b.index >= buffers_.size()) throw SourceError(SourceErrorKind::kIo, path_ + ": driver returned a bad buffer index");
  frame = Frame{};
  frame.format = format_;
  frame.width = size_.width;
  frame.height = size_.height;
  const uint8_t* base = static_cast<const uint8_t*>(buffers_[b.index].start) + (mplane_ ? plane.data_offset : 0);
  frame.plane[0] = base;
  frame.stride[0] = bytes_per_line_;
  if (format_ == PixelFormat::kNV12) {
    frame.plane[1] = base + bytes_per_line_ * size_t(size_.height);
    frame.stride[1] = bytes_per_line_;
  } else if (format_ == PixelFormat::kI420) {
    frame.plane[1] = base + bytes_per_line_ * size_t(size_.height);
    frame.stride[1] = frame.stride[2] = bytes_per_line_ / 2;
    frame.plane[2] = frame.plane[1] + frame.stride[1] * size_t((size_.height + 1) / 2);
  }
  const uint32_t used = mplane_ ? plane.bytesused - plane.data_offset : b.bytesused;
  frame.bytes_used = used ? used : buffers_[b.index].length;
  frame.sequence = b.sequence;
  frame.buffer_index = int(b.index);
  const bool monotonic = (b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  frame.capture_ns = monotonic ? int64_t(b.timestamp.tv_sec) * 1000000000 + int64_t(b.timestamp.tv_usec) * 1000
                               : monotonic_ns();
  // A transient fault is recovered from: a buffer the driver flags V4L2_BUF_FLAG_ERROR (uvcvideo
  // does on a USB hiccup: the data may be partial) or a short frame goes back to the driver and
  // the stream goes on; the next frame's sequence number shows the gap.
  const bool short_frame = frame.format != PixelFormat::kMJPEG &&
                           frame.bytes_used < packed_frame_bytes(format_, size_.width, size_.height) &&
                           frame.bytes_used < bytes_per_line_ * size_t(size_.height);
  if ((b.flags & V4L2_BUF_FLAG_ERROR) || short_frame) {
    ++skipped_;
    release(frame);
    return AcquireStatus::kTimeout;
  }
  return AcquireStatus::kFrame;
}

void V4L2Capture::release(const Frame& frame) {
  if (!streaming_ || frame.buffer_index < 0) return;
  v4l2_buffer b;
  v4l2_plane plane;
  init_buffer(b, &plane, uint32_t(frame.buffer_index));
  // A failure here (ENODEV) surfaces at the next acquire(), which polls the same fd.
  device_->xioctl(VIDIOC_QBUF, &b);
}

void V4L2Capture::stop() {
  if (!device_) return;
  if (streaming_) {
    int type = int(buf_type_);
    device_->xioctl(VIDIOC_STREAMOFF, &type);  // returns every buffer to us
    streaming_ = false;
  }
  unmap_buffers();
  device_.reset();
}

int V4L2Capture::dmabuf_fd(int index) const {
  return index >= 0 && size_t(index) < buffers_.size() ? buffers_[size_t(index)].dmabuf_fd : -1;
}

std::string V4L2Capture::describe() const {
  std::string s = "v4l2:" + path_;
  if (device_) s += " (" + device_->card() + ")";
  s += " " + to_string(size_) + " " + pixel_format_name(format_);
  if (fps_ > 0) s += " " + fps_text(fps_) + " fps";
  s += ", " + std::to_string(buffer_count_) + " mmap buffers";
  if (mplane_) s += " (multi-planar API)";
  if (dmabuf_exported_) s += ", DMABUF exported";
  return s;
}

}  // namespace platform
