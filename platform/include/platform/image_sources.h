// File sources and the PNG sequence sink, built on platform/image_file.h: a still image repeated
// (unpaced unless fps), and an image sequence (printf pattern like frames/%04d.png, or a
// directory's images in name order).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "platform/frame_convert.h"
#include "platform/frame_sink.h"
#include "platform/frame_source.h"

namespace platform {

class ImageSequenceSource : public FrameSource {
 public:
  // path: one image file (repeated `repeat` times, 0 = forever), a printf pattern with one integer
  // conversion (files read from index first_index until one is missing) or a directory.
  ImageSequenceSource(std::string path, SourceRequest request, uint64_t repeat = 0);
  void start() override;
  AcquireStatus acquire(Frame& frame, int timeout_ms) override;
  void release(const Frame&) override {}
  void stop() override {}
  PixelFormat format() const override { return format_; }
  Size size() const override { return size_; }
  std::string describe() const override;
  bool live() const override { return request_.fps > 0; }

 private:
  void load(const std::string& file);
  std::string path_;
  SourceRequest request_;
  uint64_t repeat_;
  std::vector<std::string> files_;
  bool still_ = false;
  std::vector<uint8_t> pixels_;
  PixelFormat format_ = PixelFormat::kRGB24;
  Size size_;
  uint64_t next_ = 0;
  int64_t next_due_ns_ = 0;
};

// Writes frames as PNG files; pattern has one integer conversion ("out/frame_%05d.png") or is a
// directory (frame_%05d.png inside it). Refuses to overwrite existing files unless `overwrite`.
class PngSequenceSink : public FrameSink {
 public:
  PngSequenceSink(std::string pattern, bool overwrite = false);
  using FrameSink::open;
  using FrameSink::write;
  // Grey and RGB frames are written as they are; BGR and YUV frames are converted to RGB
  // (FrameConverter: libyuv, BT.601 in the frame's range).
  void open(const FrameFormat& format, double fps) override;
  void write(const rt_resample::engine::ConstFrameView& frame, uint64_t sequence) override;
  std::string describe() const override;
  uint64_t written() const { return written_; }
  // The first file the sink will write ("" for a pattern open() refuses), for the callers'
  // up-front check (cli::check_outputs) before any work. Every file is written whole through a
  // temporary file (write_image); an existing one is refused unless `overwrite`.
  std::string first_file() const;

 private:
  std::string resolved_pattern() const;  // a directory -> DIR/frame_%05d.png
  std::string file_name(uint64_t index) const;
  std::string pattern_;
  bool overwrite_;
  uint64_t written_ = 0;
  std::vector<char> name_;
  bool convert_ = false;
  FrameConverter converter_;
  std::vector<uint8_t> rgb_;
};

}  // namespace platform
