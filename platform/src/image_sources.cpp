#include "platform/image_sources.h"

#include <dirent.h>
#include <sys/stat.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "platform/image_file.h"

namespace platform {

namespace {
bool is_directory(const std::string& p) {
  struct stat st{};
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
bool exists(const std::string& p) {
  struct stat st{};
  return stat(p.c_str(), &st) == 0;
}
bool has_image_extension(const std::string& name) {
  const auto dot = name.rfind('.');
  if (dot == std::string::npos) return false;
  std::string ext = name.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == "png" || ext == "pgm" || ext == "ppm" || ext == "pnm" || ext == "pfm";
}
// A printf pattern with exactly one integer conversion (%d, %05d, ...) and no other '%'.
bool is_index_pattern(const std::string& p) {
  const auto pct = p.find('%');
  if (pct == std::string::npos) return false;
  size_t i = pct + 1;
  while (i < p.size() && std::isdigit(static_cast<unsigned char>(p[i]))) ++i;
  return i < p.size() && (p[i] == 'd' || p[i] == 'u') && p.find('%', i) == std::string::npos;
}
std::string format_index(const std::string& pattern, uint64_t index) {
  std::vector<char> buf(pattern.size() + 32);
  std::snprintf(buf.data(), buf.size(), pattern.c_str(), static_cast<int>(index));
  return buf.data();
}

// A still image as 8-bit grey or RGB: alpha is dropped, 16-bit samples are scaled by
// 255 / maxval, float samples (PFM) are taken as 0..1, all rounded to nearest.
// 16-bit grey (and grey+alpha) images stay 16-bit: native-endian samples as stored (GREY16).
struct Image8 {
  int width = 0, height = 0, channels = 0;
  bool grey16 = false;
  std::vector<uint8_t> pixels;
};
static_assert(SourceRequest{}.max_pixels == kDefaultMaxPixels, "one default pixel limit");
Image8 read_image_8bit(const std::string& path, long long max_pixels) {
  ReadLimits limits;
  limits.max_pixels = max_pixels;
  const ImageFile f = read_image(path, limits);
  require_finite_samples(f, path);  // as rt-warp: NaN is refused, not turned into 0
  Image8 out;
  out.width = f.width();
  out.height = f.height();
  const int in_ch = f.channels();
  if (f.format == SampleFormat::kU16 && in_ch <= 2) {
    out.channels = 1;
    out.grey16 = true;
    out.pixels.resize(size_t(out.width) * out.height * 2);
    size_t o = 0;
    for (int y = 0; y < out.height; ++y)
      for (int x = 0; x < out.width; ++x, o += 2) {
        const uint16_t v = f.u16.view().at(x, y, 0);
        std::memcpy(out.pixels.data() + o, &v, 2);
      }
    return out;
  }
  out.channels = in_ch >= 3 ? 3 : 1;  // grey+alpha -> grey, RGBA -> RGB
  out.pixels.resize(size_t(out.width) * out.height * out.channels);
  size_t o = 0;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < out.channels; ++c) {
        double v;
        switch (f.format) {
          case SampleFormat::kU8: v = f.u8.view().at(x, y, c); break;
          case SampleFormat::kU16: v = f.u16.view().at(x, y, c) * 255.0 / (f.max_value > 0 ? f.max_value : 65535); break;
          default: v = double(f.f32.view().at(x, y, c)) * 255.0; break;
        }
        v = v < 0 ? 0 : v > 255 ? 255 : v;
        out.pixels[o++] = uint8_t(v + 0.5);
      }
  return out;
}
void write_png_8bit(const std::string& path, rt_resample::ImageView<const uint8_t> image) {
  write_image(path, image);
}
}  // namespace

ImageSequenceSource::ImageSequenceSource(std::string path, SourceRequest request, uint64_t repeat)
    : path_(std::move(path)), request_(request), repeat_(repeat) {}

void ImageSequenceSource::load(const std::string& file) {
  Image8 img;
  try {
    img = read_image_8bit(file, request_.max_pixels);
  } catch (const std::exception& e) {
    throw SourceError(exists(file) ? SourceErrorKind::kIo : SourceErrorKind::kNoDevice, e.what());
  }
  const Size size{img.width, img.height};
  if (size_.width == 0) {
    size_ = size;
    format_ = img.grey16 ? PixelFormat::kGREY16 : img.channels == 1 ? PixelFormat::kGREY : PixelFormat::kRGB24;
  } else if (size != size_ || img.grey16 != (format_ == PixelFormat::kGREY16) ||
             (img.channels == 1 && !img.grey16) != (format_ == PixelFormat::kGREY)) {
    throw SourceError(SourceErrorKind::kUnsupported, file + " is " + to_string(size) + " with " +
                                                         std::to_string(img.channels) +
                                                         " channel(s), unlike the first image of the sequence");
  }
  pixels_ = std::move(img.pixels);
}

void ImageSequenceSource::start() {
  files_.clear();
  size_ = {};
  next_ = 0;
  if (is_directory(path_)) {
    if (DIR* d = opendir(path_.c_str())) {
      while (dirent* e = readdir(d))
        if (has_image_extension(e->d_name)) files_.push_back(path_ + "/" + e->d_name);
      closedir(d);
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw SourceError(SourceErrorKind::kNoDevice, path_ + ": no PNG/PGM/PPM/PFM images in the directory");
  } else if (is_index_pattern(path_)) {
    // Numbered from 0 or from 1, until the first missing index.
    const uint64_t first = exists(format_index(path_, 0)) ? 0 : 1;
    for (uint64_t i = first; exists(format_index(path_, i)); ++i) files_.push_back(format_index(path_, i));
    if (files_.empty()) throw SourceError(SourceErrorKind::kNoDevice, path_ + ": no file matches the pattern");
  } else {
    if (!exists(path_)) throw SourceError(SourceErrorKind::kNoDevice, "cannot open " + path_ + ": no such file");
    files_.push_back(path_);
    still_ = true;
  }
  load(files_.front());
  if (request_.size.width > 0 && request_.size != size_)
    throw SourceError(SourceErrorKind::kUnsupported, files_.front() + " is " + to_string(size_) +
                                                         ", not the requested " + to_string(request_.size));
  next_due_ns_ = monotonic_ns();
}

AcquireStatus ImageSequenceSource::acquire(Frame& frame, int timeout_ms) {
  if (still_) {
    if (repeat_ && next_ >= repeat_) return AcquireStatus::kEnd;
  } else if (next_ >= files_.size()) {
    if (repeat_ != 0) return AcquireStatus::kEnd;  // repeat 0: loop the sequence
  }
  if (request_.fps > 0) {
    const int64_t now = monotonic_ns();
    if (next_due_ns_ - now > int64_t(timeout_ms) * 1000000) return AcquireStatus::kTimeout;
    if (next_due_ns_ > now) {
      timespec due{time_t(next_due_ns_ / 1000000000), long(next_due_ns_ % 1000000000)};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, nullptr);
    }
    next_due_ns_ += int64_t(1e9 / request_.fps);
  }
  // A sequence reads each file when its turn comes (one decode per frame; a still image decodes once).
  if (!still_ && next_ > 0) load(files_[next_ % files_.size()]);
  frame = Frame{};
  frame.format = format_;
  frame.width = size_.width;
  frame.height = size_.height;
  set_packed_planes(frame, pixels_.data());
  frame.bytes_used = pixels_.size();
  frame.sequence = next_++;
  frame.capture_ns = monotonic_ns();
  return AcquireStatus::kFrame;
}

std::string ImageSequenceSource::describe() const {
  return "file:" + path_ + " " + to_string(size_) + " " + pixel_format_name(format_) +
         (still_ ? " (still image" + std::string(repeat_ ? ")" : ", repeated)")
                 : " (" + std::to_string(files_.size()) + " images)");
}

PngSequenceSink::PngSequenceSink(std::string pattern, bool overwrite)
    : pattern_(std::move(pattern)), overwrite_(overwrite) {}

std::string PngSequenceSink::resolved_pattern() const {
  return is_directory(pattern_) ? pattern_ + "/frame_%05d.png" : pattern_;
}

std::string PngSequenceSink::first_file() const {
  const std::string p = resolved_pattern();
  if (!is_index_pattern(p)) return "";
  std::vector<char> name(p.size() + 32, '\0');
  std::snprintf(name.data(), name.size(), p.c_str(), 0);
  return name.data();
}

std::string PngSequenceSink::file_name(uint64_t index) const {
  std::snprintf(const_cast<char*>(name_.data()), name_.size(), pattern_.c_str(), static_cast<int>(index));
  return name_.data();
}

void PngSequenceSink::open(const FrameFormat& format, double) {
  using EPF = rt_resample::engine::PixelFormat;
  convert_ = format.format != EPF::kGray8 && format.format != EPF::kRgb24 && format.format != EPF::kGray16;
  if (convert_) {
    try {
      converter_.prepare(format, EPF::kRgb24);
    } catch (const std::exception& e) {
      throw SinkError(std::string("png: ") + e.what());
    }
    rgb_.assign(size_t(format.width) * format.height * 3, 0);
  }
  pattern_ = resolved_pattern();
  if (!is_index_pattern(pattern_))
    throw SinkError("png: '" + pattern_ + "' needs one integer conversion such as frame_%05d.png, or a directory");
  name_.assign(pattern_.size() + 32, '\0');
  const std::string first = file_name(0);
  const auto slash = first.rfind('/');
  if (slash != std::string::npos && !is_directory(first.substr(0, slash)))
    throw SinkError("png: directory " + first.substr(0, slash) + " does not exist");
  if (!overwrite_ && exists(first))
    throw SinkError("png: " + first + " exists; pass --overwrite to replace it");
  written_ = 0;
}

void PngSequenceSink::write(const rt_resample::engine::ConstFrameView& frame, uint64_t) {
  if (frame.format == rt_resample::engine::PixelFormat::kGray16) {  // a 16-bit grey PNG
    const std::string f = file_name(written_);
    if (!overwrite_ && exists(f)) throw SinkError("png: " + f + " exists; pass --overwrite to replace it");
    rt_resample::ImageView<const uint16_t> v{reinterpret_cast<const uint16_t*>(frame.plane[0]), frame.width, frame.height, 1,
                                             frame.stride[0] / 2, 1, 1};
    try {
      write_image(f, v);
    } catch (const std::exception& e) {
      throw SinkError(std::string("png: ") + e.what());
    }
    ++written_;
    return;
  }
  rt_resample::ImageView<const uint8_t> image;
  if (convert_) {
    const rt_resample::engine::FrameView rgb =
        rt_resample::engine::packed_frame(rt_resample::engine::PixelFormat::kRgb24, frame.width, frame.height, rgb_.data());
    converter_.convert(frame, rgb);
    image = image_of(rt_resample::engine::as_const(rgb));
  } else {
    image = image_of(frame);
  }
  const std::string f = file_name(written_);
  if (!overwrite_ && exists(f)) throw SinkError("png: " + f + " exists; pass --overwrite to replace it");
  try {
    write_png_8bit(f, image);
  } catch (const std::exception& e) {
    throw SinkError(std::string("png: ") + e.what());
  }
  ++written_;
}

std::string PngSequenceSink::describe() const { return "png:" + pattern_; }

}  // namespace platform
