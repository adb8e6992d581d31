#include "platform/y4m.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace platform {

Y4MHeader Y4MHeader::parse(const std::string& line) {
  std::istringstream in(line);
  std::string magic;
  in >> magic;
  if (magic != "YUV4MPEG2") throw std::runtime_error("not a Y4M stream (no YUV4MPEG2 signature)");
  Y4MHeader h;
  std::string colour = "420jpeg";
  for (std::string tok; in >> tok;) {
    const char tag = tok[0];
    const std::string v = tok.substr(1);
    if (tag == 'W') h.size.width = std::atoi(v.c_str());
    else if (tag == 'H') h.size.height = std::atoi(v.c_str());
    else if (tag == 'F') {
      const auto colon = v.find(':');
      const double num = std::atof(v.substr(0, colon).c_str());
      const double den = colon == std::string::npos ? 1 : std::atof(v.substr(colon + 1).c_str());
      h.fps = den > 0 ? num / den : 0;
    } else if (tag == 'C') colour = v;
    else if (tag == 'I' && v != "p" && v != "?")
      throw std::runtime_error("Y4M: interlaced streams (I" + v + ") are not supported");
  }
  if (h.size.width <= 0 || h.size.height <= 0 || h.size.width > 16384 || h.size.height > 16384)
    throw std::runtime_error("Y4M: missing or invalid W/H in the header");
  if (colour == "420jpeg" || colour == "420") { h.format = PixelFormat::kI420; h.siting = ChromaSiting::kCenter; }
  else if (colour == "420mpeg2") { h.format = PixelFormat::kI420; h.siting = ChromaSiting::kMpeg2; }
  else if (colour == "420paldv") { h.format = PixelFormat::kI420; h.siting = ChromaSiting::kTopLeft; }
  else if (colour == "444") h.format = PixelFormat::kYUV444;
  else if (colour == "mono") h.format = PixelFormat::kGREY;
  else if (colour == "mono16") h.format = PixelFormat::kGREY16;  // little-endian (ffmpeg's gray16le)
  else throw std::runtime_error("Y4M: colour space C" + colour + " is not supported (420jpeg, 420mpeg2, 420paldv, 444, mono, mono16 are)");
  return h;
}

Y4MSource::Y4MSource(std::string path, SourceRequest request, bool loop)
    : path_(std::move(path)), request_(request), loop_(loop) {}

Y4MSource::~Y4MSource() { stop(); }

void Y4MSource::start() {
  file_ = path_ == "-" ? stdin : std::fopen(path_.c_str(), "rb");
  if (!file_)
    throw SourceError(errno == ENOENT ? SourceErrorKind::kNoDevice : SourceErrorKind::kIo,
                      "cannot open " + path_ + ": " + std::strerror(errno));
  char line[1024];
  if (!std::fgets(line, sizeof line, file_))
    throw SourceError(SourceErrorKind::kIo, path_ + ": empty file, not a Y4M stream");
  std::string l(line);
  if (l.empty() || l.back() != '\n') throw SourceError(SourceErrorKind::kIo, path_ + ": Y4M header too long");
  l.pop_back();
  try {
    header_ = Y4MHeader::parse(l);
  } catch (const std::exception& e) {
    throw SourceError(SourceErrorKind::kUnsupported, path_ + ": " + e.what());
  }
  if (header_.format == PixelFormat::kI420 && (header_.size.width % 2 || header_.size.height % 2))
    throw SourceError(SourceErrorKind::kUnsupported, path_ + ": odd-sized 4:2:0 Y4M is not supported");
  if (request_.size.width > 0 && request_.size != header_.size)
    throw SourceError(SourceErrorKind::kUnsupported, path_ + " is " + to_string(header_.size) +
                                                         ", not the requested " + to_string(request_.size));
  const long long pixels = (long long)header_.size.width * header_.size.height;
  if (pixels > request_.max_pixels)
    throw SourceError(SourceErrorKind::kUnsupported, path_ + ": " + to_string(header_.size) + " frames are over the limit of " +
                                                         std::to_string(request_.max_pixels) + " pixels (--max-pixels raises it)");
  const std::size_t frame_bytes = packed_frame_bytes(header_.format, header_.size.width, header_.size.height);
  // A regular file must hold at least one whole frame: a header alone is refused before the frame
  // buffers are allocated.
  struct stat st {};
  const long here = std::ftell(file_);
  if (::fstat(::fileno(file_), &st) == 0 && S_ISREG(st.st_mode) && here >= 0 &&
      (long long)st.st_size - here < (long long)frame_bytes + 6)
    throw SourceError(SourceErrorKind::kIo, path_ + ": truncated: the file holds " + std::to_string(st.st_size - here) +
                                                " bytes after the header, less than one " + to_string(header_.size) +
                                                " frame (" + std::to_string(frame_bytes) + " bytes)");
  for (auto& b : buffers_) b.assign(frame_bytes, 0);
  data_start_ = path_ == "-" ? -1 : here;
  next_due_ns_ = monotonic_ns();
}

AcquireStatus Y4MSource::acquire(Frame& frame, int timeout_ms) {
  const double fps = request_.fps;  // paced only when asked
  if (fps > 0) {
    const int64_t now = monotonic_ns();
    if (next_due_ns_ - now > int64_t(timeout_ms) * 1000000) return AcquireStatus::kTimeout;
    if (next_due_ns_ > now) {
      timespec due{time_t(next_due_ns_ / 1000000000), long(next_due_ns_ % 1000000000)};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, nullptr);
    }
    next_due_ns_ += int64_t(1e9 / fps);
  }
  for (int attempt = 0; attempt < 2; ++attempt) {
    char line[256];
    if (std::fgets(line, sizeof line, file_)) {
      if (std::strncmp(line, "FRAME", 5) != 0)
        throw SourceError(SourceErrorKind::kIo, path_ + ": corrupt stream (no FRAME marker at frame " +
                                                    std::to_string(next_) + ")");
      const int k = held_.take(next_);
      std::vector<uint8_t>& buffer_ = buffers_[k];
      const std::size_t got = std::fread(buffer_.data(), 1, buffer_.size(), file_);
      if (got != buffer_.size()) {  // the stream ends inside a frame: an error, not an end
        held_.give(k);
        throw SourceError(SourceErrorKind::kIo, path_ + ": frame " + std::to_string(next_ + 1) + " is truncated (" +
                                                    std::to_string(got) + " of " + std::to_string(buffer_.size()) +
                                                    " bytes after " + std::to_string(next_) + " whole frames)");
      }
      frame = Frame{};
      frame.format = header_.format;
      frame.width = header_.size.width;
      frame.height = header_.size.height;
      set_packed_planes(frame, buffer_.data());
      frame.bytes_used = buffer_.size();
      frame.buffer_index = k;
      frame.sequence = next_++;
      frame.capture_ns = monotonic_ns();
      return AcquireStatus::kFrame;
    }
    if (!loop_ || data_start_ < 0 || next_ == 0) return AcquireStatus::kEnd;
    std::clearerr(file_);
    std::fseek(file_, data_start_, SEEK_SET);
  }
  return AcquireStatus::kEnd;
}

void Y4MSource::stop() {
  if (file_ && file_ != stdin) std::fclose(file_);
  file_ = nullptr;
}

std::string Y4MSource::describe() const {
  return "y4m:" + path_ + " " + to_string(header_.size) + " " + pixel_format_name(header_.format) +
         (header_.format == PixelFormat::kI420 ? std::string(" (chroma ") + chroma_siting_name(header_.siting) + ")" : "");
}

Y4MSink::Y4MSink(std::string path, bool chroma420, bool overwrite)
    : path_(std::move(path)), chroma420_(chroma420), overwrite_(overwrite) {}

Y4MSink::~Y4MSink() { abort(); }  // not closed: the run did not finish

void Y4MSink::open(const FrameFormat& format, double fps) {
  using EPF = rt_resample::engine::PixelFormat;
  if (path_ == "-") {
    fd_ = STDOUT_FILENO;
  } else {
    struct stat st;
    const bool exists = ::stat(path_.c_str(), &st) == 0;
    // A stream (a FIFO, a device, /dev/stdout even when it is a redirected file) is written as it
    // goes: a temporary file beside it would be in /dev or replace the stream.
    if (path_.rfind("/dev/", 0) == 0 || (exists && (S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode)))) {
      fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
      if (fd_ < 0) throw SinkError("y4m: cannot open " + path_ + ": " + std::strerror(errno));
      own_fd_ = true;
    } else {
      if (!overwrite_ && exists) throw SinkError("y4m: " + path_ + " exists; pass --overwrite to replace it");
      try {
        file_ = std::make_unique<rt_resample::cli::AtomicFile>(path_);
      } catch (const std::exception& e) {
        throw SinkError(std::string("y4m: ") + e.what());
      }
      fd_ = file_->fd();
    }
  }
  format_ = format;
  size_t payload = 0;
  try {
    switch (format.format) {
      case EPF::kGray8:
      case EPF::kRgb24:
      case EPF::kBgr24: {
        mode_ = Mode::kEncode;
        const ImageFormat image = image_format_of(format);
        const PixelFormat pf = image.channels == 1 ? PixelFormat::kGREY
                               : chroma420_         ? PixelFormat::kI420
                                                    : PixelFormat::kYUV444;
        YuvOptions yuv;
        yuv.siting = ChromaSiting::kMpeg2;
        encoder_.prepare(image, pf, yuv);
        if (format.format == EPF::kBgr24) {
          converter_.prepare(format, EPF::kRgb24);
          rgb_.assign(size_t(format.width) * format.height * 3, 0);
        }
        payload = encoder_.frame_bytes();
        colour_ = pf == PixelFormat::kGREY ? "mono" : pf == PixelFormat::kI420 ? "420mpeg2" : "444";
        break;
      }
      case EPF::kYuyv:
        if (!chroma420_) {
          mode_ = Mode::kYuyv422;
          payload = size_t(format.width) * format.height * 2;
          colour_ = "422";
          break;
        }
        [[fallthrough]];
      case EPF::kNv12:
      case EPF::kI420:
        mode_ = Mode::kConvert;
        converter_.prepare(format, EPF::kI420);
        payload = rt_resample::engine::packed_frame_bytes(EPF::kI420, format.width, format.height);
        colour_ = "420mpeg2";
        break;
      case EPF::kGray16:
        mode_ = Mode::kCopy;
        converter_.prepare(format, EPF::kGray16);
        payload = rt_resample::engine::packed_frame_bytes(EPF::kGray16, format.width, format.height);
        colour_ = "mono16";
        break;
      default:
        throw std::invalid_argument(std::string("cannot write ") + rt_resample::engine::pixel_format_name(format.format));
    }
  } catch (const std::exception& e) {
    throw SinkError(std::string("y4m: ") + e.what());
  }
  // Rate as a fraction with 1/1000 resolution (Y4M wants integers).
  const long num = fps > 0 ? long(fps * 1000 + 0.5) : 30000, den = 1000;
  const bool full = format.range == YuvRange::kFull && mode_ != Mode::kEncode;
  std::string header = "YUV4MPEG2 W" + std::to_string(format.width) + " H" + std::to_string(format.height) +
                       " F" + std::to_string(num) + ":" + std::to_string(den) + " Ip A1:1 C" + colour_ +
                       (full ? " XCOLORRANGE=FULL" : "") + "\n";
  const std::string marker = "FRAME\n";
  buffer_.assign(marker.size() + payload, 0);
  std::memcpy(buffer_.data(), marker.data(), marker.size());
  auto* p = reinterpret_cast<const uint8_t*>(header.data());
  std::vector<uint8_t> h(p, p + header.size());
  // Write the header through the same loop as frames.
  std::swap(h, buffer_);
  try {
    write_all();
  } catch (...) {
    std::swap(h, buffer_);
    throw;
  }
  std::swap(h, buffer_);
}

void Y4MSink::write_all() {
  size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      if (errno == EPIPE) throw SinkClosed("y4m: the reader closed the pipe");
      throw SinkError("y4m: write to " + path_ + " failed: " + std::strerror(errno));
    }
    done += size_t(n);
  }
}

void Y4MSink::write(const rt_resample::engine::ConstFrameView& frame, uint64_t) {
  using EPF = rt_resample::engine::PixelFormat;
  uint8_t* payload = buffer_.data() + 6;
  switch (mode_) {
    case Mode::kEncode:
      if (frame.format == EPF::kBgr24) {
        const rt_resample::engine::FrameView rgb =
            rt_resample::engine::packed_frame(EPF::kRgb24, frame.width, frame.height, rgb_.data());
        converter_.convert(frame, rgb);
        encoder_.encode(image_of(rt_resample::engine::as_const(rgb)), payload);
      } else {
        encoder_.encode(image_of(frame), payload);
      }
      break;
    case Mode::kConvert:
      converter_.convert(frame, rt_resample::engine::packed_frame(EPF::kI420, frame.width, frame.height, payload));
      break;
    case Mode::kYuyv422: yuyv_to_i422(frame, payload); break;
    case Mode::kCopy:
      converter_.convert(frame, rt_resample::engine::packed_frame(frame.format, frame.width, frame.height, payload));
      break;
  }
  write_all();
}

void Y4MSink::close() {
  if (own_fd_ && fd_ >= 0) ::close(fd_);
  fd_ = -1;
  own_fd_ = false;
  if (file_) {
    auto file = std::move(file_);
    try {
      file->commit();  // every frame written: the temporary file becomes the target
    } catch (const std::exception& e) {
      throw SinkError(std::string("y4m: ") + e.what());
    }
  }
}

void Y4MSink::abort() {
  if (own_fd_ && fd_ >= 0) ::close(fd_);
  fd_ = -1;
  own_fd_ = false;
  file_.reset();  // removes the temporary file
}

std::string Y4MSink::describe() const { return "y4m:" + path_; }

}  // namespace platform
