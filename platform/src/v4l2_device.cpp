#include "platform/v4l2_device.h"

#include <dirent.h>
#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <sstream>

namespace platform {

uint32_t fourcc_of(PixelFormat format) {
  switch (format) {
    case PixelFormat::kRGB24: return V4L2_PIX_FMT_RGB24;
    case PixelFormat::kBGR24: return V4L2_PIX_FMT_BGR24;
    case PixelFormat::kYUYV: return V4L2_PIX_FMT_YUYV;
    case PixelFormat::kNV12: return V4L2_PIX_FMT_NV12;
    case PixelFormat::kI420: return V4L2_PIX_FMT_YUV420;
    case PixelFormat::kGREY: return V4L2_PIX_FMT_GREY;
    case PixelFormat::kMJPEG: return V4L2_PIX_FMT_MJPEG;
    case PixelFormat::kGREY16: return V4L2_PIX_FMT_Y16;
    case PixelFormat::kYUV444: return 0;
  }
  return 0;
}

std::optional<PixelFormat> from_v4l2_fourcc(uint32_t fourcc) {
  switch (fourcc) {
    case V4L2_PIX_FMT_RGB24: return PixelFormat::kRGB24;
    case V4L2_PIX_FMT_BGR24: return PixelFormat::kBGR24;
    case V4L2_PIX_FMT_YUYV: return PixelFormat::kYUYV;
    case V4L2_PIX_FMT_NV12: return PixelFormat::kNV12;
    case V4L2_PIX_FMT_YUV420: return PixelFormat::kI420;
    case V4L2_PIX_FMT_GREY: return PixelFormat::kGREY;
    case V4L2_PIX_FMT_Y16: return PixelFormat::kGREY16;
    case V4L2_PIX_FMT_MJPEG:
    case V4L2_PIX_FMT_JPEG: return PixelFormat::kMJPEG;
    default: return std::nullopt;
  }
}

std::string fourcc_string(uint32_t f) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = char((f >> (8 * i)) & 0xff);
    s += (c >= 32 && c < 127) ? c : '.';
  }
  return s;
}

namespace {
SourceErrorKind kind_of(int err) {
  switch (err) {
    case ENOENT:
    case ENXIO: return SourceErrorKind::kNoDevice;
    case ENODEV: return SourceErrorKind::kVanished;
    case EBUSY: return SourceErrorKind::kBusy;
    default: return SourceErrorKind::kIo;
  }
}
}  // namespace

V4L2Device::V4L2Device(const std::string& path) : path_(path) {
  do {
    fd_ = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  } while (fd_ < 0 && errno == EINTR);
  if (fd_ < 0) {
    const int err = errno;
    const SourceErrorKind kind = err == ENODEV ? SourceErrorKind::kNoDevice : kind_of(err);
    throw SourceError(kind, "cannot open " + path + ": " + std::strerror(err) +
                                (err == ENOENT ? " (no such device; see --list-devices)" : ""));
  }
  v4l2_capability cap{};
  if (xioctl(VIDIOC_QUERYCAP, &cap) < 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw SourceError(err == ENOTTY ? SourceErrorKind::kNoDevice : kind_of(err),
                      path + " is not a V4L2 device (VIDIOC_QUERYCAP: " + std::strerror(err) + ")");
  }
  card_ = reinterpret_cast<const char*>(cap.card);
  driver_ = reinterpret_cast<const char*>(cap.driver);
  caps_ = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
}

V4L2Device::~V4L2Device() {
  if (fd_ >= 0) ::close(fd_);
}

bool V4L2Device::can_capture() const {
  return (caps_ & (V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_VIDEO_CAPTURE_MPLANE)) && (caps_ & V4L2_CAP_STREAMING);
}
bool V4L2Device::can_output() const {
  return (caps_ & (V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_VIDEO_OUTPUT_MPLANE)) && (caps_ & V4L2_CAP_STREAMING);
}
bool V4L2Device::multiplanar() const {
  return caps_ & (V4L2_CAP_VIDEO_CAPTURE_MPLANE | V4L2_CAP_VIDEO_OUTPUT_MPLANE);
}

int V4L2Device::xioctl(unsigned long request, void* arg) const {
  int r;
  do {
    r = ::ioctl(fd_, request, arg);
  } while (r < 0 && errno == EINTR);
  return r;
}

void V4L2Device::fail(const std::string& what) const {
  const int err = errno;
  std::string msg = path_ + ": " + what + ": " + std::strerror(err);
  if (err == ENODEV) msg += " (the device went away)";
  if (err == EBUSY) msg += " (the device is busy: another program is using it)";
  if (err == EIO) msg += " (an error in the driver or the hardware)";
  throw SourceError(kind_of(err), msg);
}

std::vector<V4L2FormatInfo> V4L2Device::enumerate_formats(uint32_t buf_type) const {
  std::vector<V4L2FormatInfo> out;
  for (uint32_t i = 0;; ++i) {
    v4l2_fmtdesc d{};
    d.index = i;
    d.type = buf_type;
    if (xioctl(VIDIOC_ENUM_FMT, &d) < 0) break;
    V4L2FormatInfo info;
    info.fourcc = d.pixelformat;
    info.description = reinterpret_cast<const char*>(d.description);
    for (uint32_t j = 0;; ++j) {
      v4l2_frmsizeenum fs{};
      fs.index = j;
      fs.pixel_format = d.pixelformat;
      if (xioctl(VIDIOC_ENUM_FRAMESIZES, &fs) < 0) break;
      auto add = [&](uint32_t w, uint32_t h) {
        V4L2FrameSize size{{int(w), int(h)}, {}};
        for (uint32_t k = 0; k < 64; ++k) {
          v4l2_frmivalenum fi{};
          fi.index = k;
          fi.pixel_format = d.pixelformat;
          fi.width = w;
          fi.height = h;
          if (xioctl(VIDIOC_ENUM_FRAMEINTERVALS, &fi) < 0 || fi.type != V4L2_FRMIVAL_TYPE_DISCRETE) break;
          if (fi.discrete.numerator) size.fps.push_back(double(fi.discrete.denominator) / fi.discrete.numerator);
        }
        info.sizes.push_back(size);
      };
      if (fs.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
        add(fs.discrete.width, fs.discrete.height);
      } else {
        info.stepwise = true;
        add(fs.stepwise.min_width, fs.stepwise.min_height);
        add(fs.stepwise.max_width, fs.stepwise.max_height);
        break;
      }
    }
    out.push_back(std::move(info));
  }
  return out;
}

namespace {
// Calls f(id, name) for every control of the device until f returns true.
template <typename F>
void for_each_control(const V4L2Device& d, F&& f) {
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL | V4L2_CTRL_FLAG_NEXT_COMPOUND;
  while (d.xioctl(VIDIOC_QUERYCTRL, &q) == 0) {
    if (f(q.id, reinterpret_cast<const char*>(q.name))) return;
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL | V4L2_CTRL_FLAG_NEXT_COMPOUND;
  }
}
}  // namespace

std::vector<std::string> V4L2Device::control_names() const {
  std::vector<std::string> out;
  for_each_control(*this, [&](uint32_t, const char* name) {
    out.emplace_back(name);
    return false;
  });
  return out;
}

std::optional<uint32_t> V4L2Device::find_control(const std::string& name) const {
  std::optional<uint32_t> id;
  for_each_control(*this, [&](uint32_t i, const char* n) {
    if (name == n) id = i;
    return id.has_value();
  });
  return id;
}

void V4L2Device::set_control(uint32_t id, int64_t value) const {
  v4l2_ext_control c{};
  c.id = id;
  c.value64 = value;
  v4l2_queryctrl q{};
  q.id = id;
  if (xioctl(VIDIOC_QUERYCTRL, &q) == 0 && q.type != V4L2_CTRL_TYPE_INTEGER64) c.value = int32_t(value);
  v4l2_ext_controls cs{};
  cs.which = V4L2_CTRL_WHICH_CUR_VAL;
  cs.count = 1;
  cs.controls = &c;
  if (xioctl(VIDIOC_S_EXT_CTRLS, &cs) < 0) fail("setting control " + std::to_string(id));
}

std::vector<std::string> find_v4l2_nodes(bool capture) {
  std::vector<std::string> out;
  if (DIR* d = opendir("/dev")) {
    while (dirent* e = readdir(d)) {
      if (std::strncmp(e->d_name, "video", 5) != 0) continue;
      const std::string path = std::string("/dev/") + e->d_name;
      try {
        V4L2Device dev(path);
        if (capture ? dev.can_capture() : dev.can_output()) out.push_back(path);
      } catch (const SourceError&) {
      }
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) {
    return a.size() != b.size() ? a.size() < b.size() : a < b;
  });
  return out;
}

std::string describe_v4l2_devices() {
  std::vector<std::string> nodes;
  if (DIR* d = opendir("/dev")) {
    while (dirent* e = readdir(d))
      if (std::strncmp(e->d_name, "video", 5) == 0) nodes.push_back(std::string("/dev/") + e->d_name);
    closedir(d);
  }
  std::sort(nodes.begin(), nodes.end(), [](const std::string& a, const std::string& b) {
    return a.size() != b.size() ? a.size() < b.size() : a < b;
  });
  std::ostringstream out;
  if (nodes.empty()) out << "V4L2: no /dev/video* devices\n";
  for (const auto& path : nodes) {
    try {
      V4L2Device dev(path);
      const bool cap = dev.can_capture(), outp = dev.can_output();
      out << "v4l2:" << path << "  " << dev.card() << " (" << dev.driver() << ")"
          << (cap ? "  capture" : "") << (outp ? "  output" : "") << (!cap && !outp ? "  (no video streaming)" : "")
          << "\n";
      for (uint32_t type : {uint32_t(V4L2_BUF_TYPE_VIDEO_CAPTURE), uint32_t(V4L2_BUF_TYPE_VIDEO_OUTPUT)}) {
        if ((type == V4L2_BUF_TYPE_VIDEO_CAPTURE && !cap) || (type == V4L2_BUF_TYPE_VIDEO_OUTPUT && !outp)) continue;
        for (const auto& f : dev.enumerate_formats(type)) {
          const auto pf = from_v4l2_fourcc(f.fourcc);
          out << "    " << fourcc_string(f.fourcc) << " " << f.description
              << (pf ? std::string(" [--format ") + pixel_format_name(*pf) + "]" : std::string(" [not supported]"));
          if (f.stepwise && f.sizes.size() == 2)
            out << "  " << to_string(f.sizes[0].size) << " .. " << to_string(f.sizes[1].size);
          out << "\n";
          if (!f.stepwise)
            for (const auto& s : f.sizes) {
              out << "      " << to_string(s.size);
              for (double r : s.fps) {
                char b[32];
                std::snprintf(b, sizeof b, " %.4g", r);
                out << b;
              }
              out << (s.fps.empty() ? "" : " fps") << "\n";
            }
        }
      }
    } catch (const SourceError& e) {
      out << "v4l2:" << path << "  " << e.what() << "\n";
    }
  }
  return out.str();
}

}  // namespace platform
