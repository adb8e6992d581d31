// YUV4MPEG2 (Y4M) streams: a reader (file source) and a writer (sink to stdout or a file, for
// ffmpeg/ffplay). Writer: C444 for RGB, Cmono for grey, or C420mpeg2 on request.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "platform/frame_convert.h"
#include "platform/frame_decoder.h"
#include "platform/frame_sink.h"
#include "platform/frame_source.h"
#include "rt_resample/atomic_output.h"

namespace platform {

struct Y4MHeader {
  Size size;
  double fps = 0;
  PixelFormat format = PixelFormat::kI420;  // kI420, kYUV444, kGREY or kGREY16 (Cmono16)
  ChromaSiting siting = ChromaSiting::kCenter;
  // Parses "YUV4MPEG2 W.. H.. F..:.. C..." (one line without '\n'). Throws std::runtime_error.
  static Y4MHeader parse(const std::string& line);
};

// Reads a .y4m file ("-" = stdin); loops when `loop` is set, else ends.
class Y4MSource : public FrameSource {
 public:
  Y4MSource(std::string path, SourceRequest request, bool loop = false);
  ~Y4MSource() override;
  void start() override;
  AcquireStatus acquire(Frame& frame, int timeout_ms) override;
  void release(const Frame& frame) override { held_.give(frame.buffer_index); }
  void stop() override;
  PixelFormat format() const override { return header_.format; }
  Size size() const override { return header_.size; }
  std::string describe() const override;
  ChromaSiting siting() const { return header_.siting; }
  bool live() const override { return request_.fps > 0; }
  // Frames are read into a ring of kRing buffers, each reused only once released.
  static constexpr int kRing = 4;
  int holdable_frames() const override { return kRing - 1; }

 private:
  std::string path_;
  SourceRequest request_;
  bool loop_;
  std::FILE* file_ = nullptr;
  long data_start_ = 0;
  Y4MHeader header_;
  std::vector<uint8_t> buffers_[kRing];
  HeldBuffers<kRing> held_;
  uint64_t next_ = 0;
  int64_t next_due_ns_ = 0;
};

// What the sink writes for each working format:
//   i420, nv12   C420mpeg2 (the engine's siting; NV12's chroma deinterleaved, libyuv)
//   yuyv         C422 (deinterleaved, libyuv), or C420mpeg2 with chroma420 (rows averaged)
//   gray8        Cmono
//   gray16       Cmono16 (native-endian uint16: little-endian on the targets, as ffmpeg reads it)
//   rgb24, bgr24 C444, or C420mpeg2 with chroma420 (FrameEncoder, scalar; BGR swapped first)
// Full-range YUV (decoded MJPEG) is tagged XCOLORRANGE=FULL (ffmpeg's extension).
class Y4MSink : public FrameSink {
 public:
  // path "-" writes to stdout; a FIFO, a character device or a path under /dev/ is written
  // directly; a file is written to a temporary file beside it (rt_resample/atomic_output.h) that
  // close() renames into place and abort() (or the destructor, without close()) removes. An
  // existing file is refused (SinkError at open()) unless `overwrite`. chroma420: RGB and YUYV
  // frames as C420mpeg2 instead of C444 / C422.
  explicit Y4MSink(std::string path, bool chroma420 = false, bool overwrite = false);
  ~Y4MSink() override;
  using FrameSink::open;
  using FrameSink::write;
  void open(const FrameFormat& format, double fps) override;
  void write(const rt_resample::engine::ConstFrameView& frame, uint64_t sequence) override;
  void close() override;
  void abort() override;
  std::string describe() const override;
  // The Y4M colour space written ("420mpeg2", "422", "444", "mono"), valid after open().
  const std::string& colour() const { return colour_; }

 private:
  void write_all();  // buffer_ to fd_, retried on EINTR/short writes
  std::string path_;
  bool chroma420_, overwrite_;
  int fd_ = -1;
  bool own_fd_ = false;
  std::unique_ptr<rt_resample::cli::AtomicFile> file_;  // a regular file: written through a temporary file
  enum class Mode { kEncode, kConvert, kYuyv422, kCopy } mode_ = Mode::kEncode;
  FrameFormat format_;
  FrameEncoder encoder_;
  FrameConverter converter_;           // YUV to I420, BGR to RGB
  std::vector<uint8_t> rgb_;           // BGR swapped to RGB for the encoder
  std::string colour_;
  std::vector<uint8_t> buffer_;
};

}  // namespace platform
