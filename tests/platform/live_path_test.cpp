// The live path's formats outside the pipeline test's engine comparison: MJPEG decoded straight
// to I420 (against libturbojpeg's own planes), the Y4M sink's payload per working format (against
// planes split here), FrameConverter against the scalar BT.601 definitions, and the RGB
// behaviour kept bit for bit (BGR24 frames write what RGB24 frames wrote).
#include <doctest/doctest.h>

#include <turbojpeg.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "platform/frame_convert.h"
#include "platform/image_sources.h"
#include "platform/frame_decoder.h"
#include "platform/pipeline.h"
#include "platform/synthetic_source.h"
#include "platform/warp_processor.h"
#include "platform/y4m.h"
#include "rt_resample/engine/resampler.h"
#include "rt_resample/kernels.h"
#include "rt_resample/warps.h"

using namespace platform;
namespace eng = rt_resample::engine;

namespace {
// A synthetic frame of `format` (its own buffer).
struct OwnedFrame {
  std::vector<uint8_t> bytes;
  eng::FrameView view;
};
OwnedFrame synthetic(PixelFormat format, int w, int h, uint64_t n) {
  SourceRequest req;
  req.size = {w, h};
  req.format = format;
  SyntheticSource src(req);
  src.start();
  Frame f;
  for (uint64_t i = 0; i <= n; ++i) REQUIRE(src.acquire(f, 100) == AcquireStatus::kFrame);
  OwnedFrame o;
  const eng::PixelFormat ef = *engine_format(format);
  o.bytes.resize(eng::packed_frame_bytes(ef, w, h));
  o.view = eng::packed_frame(ef, w, h, o.bytes.data());
  FrameConverter copy;
  copy.prepare({ef, w, h, YuvRange::kLimited}, ef);
  copy.convert(FrameDecoder::view(f), o.view);
  return o;
}

std::string temp_path() {
  char path[] = "/tmp/qiwarp-live-XXXXXX";
  const int fd = mkstemp(path);
  REQUIRE(fd >= 0);
  ::close(fd);
  std::remove(path);
  return path;
}
std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
// The payload of frame n of a Y4M file whose frames are `bytes` long; the header line in *header.
std::vector<uint8_t> y4m_frame(const std::vector<uint8_t>& file, size_t bytes, int n, std::string* header) {
  const auto nl = std::find(file.begin(), file.end(), uint8_t('\n'));
  *header = std::string(file.begin(), nl);
  const size_t start = size_t(nl - file.begin()) + 1 + size_t(n) * (6 + bytes) + 6;
  REQUIRE(file.size() >= start + bytes);
  return std::vector<uint8_t>(file.begin() + std::ptrdiff_t(start), file.begin() + std::ptrdiff_t(start + bytes));
}

// A source of one JPEG repeated (MJPEG as a webcam sends it).
class JpegSource : public FrameSource {
 public:
  JpegSource(std::vector<uint8_t> jpeg, Size size) : jpeg_(std::move(jpeg)), size_(size) {}
  void start() override {}
  AcquireStatus acquire(Frame& f, int) override {
    f = Frame{};
    f.format = PixelFormat::kMJPEG;
    f.width = size_.width;
    f.height = size_.height;
    f.plane[0] = jpeg_.data();
    f.bytes_used = jpeg_.size();
    f.sequence = n_++;
    f.capture_ns = monotonic_ns();
    return AcquireStatus::kFrame;
  }
  void release(const Frame&) override {}
  void stop() override {}
  PixelFormat format() const override { return PixelFormat::kMJPEG; }
  Size size() const override { return size_; }
  std::string describe() const override { return "jpeg"; }
  bool live() const override { return false; }
  int holdable_frames() const override { return 16; }  // one buffer that never changes

 private:
  std::vector<uint8_t> jpeg_;
  Size size_;
  uint64_t n_ = 0;
};

class KeepLast : public FrameSink {
 public:
  using FrameSink::open;
  using FrameSink::write;
  void open(const FrameFormat& f, double) override { format = f; }
  void write(const eng::ConstFrameView& frame, uint64_t) override {
    bytes.clear();
    FrameConverter copy;  // allocation is fine here: a test sink
    copy.prepare(format, format.format);
    bytes.resize(eng::packed_frame_bytes(format.format, frame.width, frame.height));
    copy.convert(frame, eng::packed_frame(format.format, frame.width, frame.height, bytes.data()));
  }
  std::string describe() const override { return "keep-last"; }
  FrameFormat format;
  std::vector<uint8_t> bytes;
};
}  // namespace

TEST_CASE("MJPEG goes to the engine as I420 decoded by libturbojpeg into the planes, for 4:2:0, 4:2:2 and grey JPEGs") {
  const int w = 320, h = 240;
  const OwnedFrame rgb = synthetic(PixelFormat::kRGB24, w, h, 3);
  const rt_resample::CoordMap map =
      rt_resample::sample_map(w, h, rt_resample::projective_map(rt_resample::rotation(2.5, (w - 1) / 2.0, (h - 1) / 2.0), w, h));
  const rt_resample::KernelDef& k = *rt_resample::find_kernel("sacht-quadratic");
  const rt_resample::BorderSpec border{rt_resample::Border::kConstant, 0.0};
  tjhandle enc = tjInitCompress(), dec = tjInitDecompress();
  for (int sub : {TJSAMP_420, TJSAMP_422, TJSAMP_GRAY}) {
    CAPTURE(sub);
    unsigned char* jpeg = nullptr;
    unsigned long size = 0;
    REQUIRE(tjCompress2(enc, rgb.bytes.data(), w, 0, h, TJPF_RGB, &jpeg, &size, sub, 90, 0) == 0);
    const std::vector<uint8_t> bytes(jpeg, jpeg + size);
    tjFree(jpeg);
    // The expected I420: libturbojpeg's planes at the JPEG's subsampling, 4:2:2 chroma rows
    // averaged in pairs (rounding up), grey with neutral chroma.
    std::vector<uint8_t> want_in(eng::packed_frame_bytes(eng::PixelFormat::kI420, w, h), 128);
    const int cw = w / 2, ch = h / 2;
    std::vector<uint8_t> cu(size_t(cw) * h), cv(cu.size());
    unsigned char* planes[3] = {want_in.data(), sub == TJSAMP_422 ? cu.data() : want_in.data() + w * h,
                                sub == TJSAMP_422 ? cv.data() : want_in.data() + w * h + cw * ch};
    int strides[3] = {w, cw, cw};
    REQUIRE(tjDecompressToYUVPlanes(dec, bytes.data(), bytes.size(), planes, w, strides, h, TJFLAG_FASTDCT) == 0);
    if (sub == TJSAMP_422)
      for (int j = 0; j < ch; ++j)
        for (int i = 0; i < cw; ++i) {
          want_in[size_t(w) * h + size_t(j) * cw + i] = uint8_t((cu[size_t(2 * j) * cw + i] + cu[size_t(2 * j + 1) * cw + i] + 1) / 2);
          want_in[size_t(w) * h + size_t(cw) * ch + size_t(j) * cw + i] =
              uint8_t((cv[size_t(2 * j) * cw + i] + cv[size_t(2 * j + 1) * cw + i] + 1) / 2);
        }
    if (sub == TJSAMP_GRAY) std::fill(want_in.begin() + w * h, want_in.end(), uint8_t(128));
    eng::ResamplerOptions ro;
    ro.border = border;
    eng::Resampler direct(k, eng::PixelFormat::kI420, w, h, map, ro);
    std::vector<uint8_t> want(want_in.size());
    direct.process(eng::packed_frame(eng::PixelFormat::kI420, w, h, static_cast<const uint8_t*>(want_in.data())),
                   eng::packed_frame(eng::PixelFormat::kI420, w, h, want.data()));

    JpegSource src(bytes, {w, h});
    EngineWarpProcessor proc(k, map, Size{w, h}, border);
    KeepLast sink;
    PipelineOptions opt;
    opt.max_frames = 3;
    Pipeline p(src, proc, sink, opt);
    p.start();
    while (!p.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const PipelineResult r = p.join();
    CHECK(!r.failed);
    CHECK(r.corrupt == 0);
    CHECK(p.input_mode() == Pipeline::Input::kDecode);
    CHECK(sink.format == FrameFormat{eng::PixelFormat::kI420, w, h, YuvRange::kFull});
    CHECK(sink.bytes == want);
  }
  tjDestroy(enc);
  tjDestroy(dec);
}

TEST_CASE("Y4M sink: I420 and NV12 as C420mpeg2, YUYV as C422 (or 4:2:0 on request), grey as Cmono, planes exact") {
  const int w = 256, h = 32;
  struct Case {
    PixelFormat format;
    bool chroma420;
    const char* colour;
  };
  for (const Case& c : {Case{PixelFormat::kI420, false, "C420mpeg2"}, Case{PixelFormat::kNV12, false, "C420mpeg2"},
                        Case{PixelFormat::kYUYV, false, "C422"}, Case{PixelFormat::kYUYV, true, "C420mpeg2"},
                        Case{PixelFormat::kGREY, false, "Cmono"}}) {
    CAPTURE(pixel_format_name(c.format));
    CAPTURE(c.chroma420);
    const OwnedFrame f = synthetic(c.format, w, h, 1);
    const std::vector<uint8_t>& b = f.bytes;
    // The planes, split here.
    std::vector<uint8_t> want;
    const size_t n = size_t(w) * h, q = n / 4;
    switch (c.format) {
      case PixelFormat::kI420:
      case PixelFormat::kGREY: want = b; break;
      case PixelFormat::kNV12:
        want.assign(b.begin(), b.begin() + std::ptrdiff_t(n));
        for (size_t i = 0; i < q; ++i) want.push_back(b[n + 2 * i]);
        for (size_t i = 0; i < q; ++i) want.push_back(b[n + 2 * i + 1]);
        break;
      default: {  // YUYV
        std::vector<uint8_t> y, u, v;
        for (size_t i = 0; i < n / 2; ++i) {
          y.push_back(b[4 * i]);
          u.push_back(b[4 * i + 1]);
          y.push_back(b[4 * i + 2]);
          v.push_back(b[4 * i + 3]);
        }
        if (c.chroma420) {  // rows averaged in pairs, rounding up
          std::vector<uint8_t> u2, v2;
          for (int j = 0; j < h / 2; ++j)
            for (int i = 0; i < w / 2; ++i) {
              u2.push_back(uint8_t((u[size_t(2 * j) * (w / 2) + i] + u[size_t(2 * j + 1) * (w / 2) + i] + 1) / 2));
              v2.push_back(uint8_t((v[size_t(2 * j) * (w / 2) + i] + v[size_t(2 * j + 1) * (w / 2) + i] + 1) / 2));
            }
          u = u2;
          v = v2;
        }
        want = y;
        want.insert(want.end(), u.begin(), u.end());
        want.insert(want.end(), v.begin(), v.end());
      }
    }
    const std::string path = temp_path();
    {
      Y4MSink sink(path, c.chroma420);
      sink.open(FrameFormat{f.view.format, w, h, YuvRange::kLimited}, 25);
      sink.write(eng::as_const(f.view), 0);
      sink.write(eng::as_const(f.view), 1);
      sink.close();
    }
    std::string header;
    const auto file = read_file(path);
    std::remove(path.c_str());
    CHECK(y4m_frame(file, want.size(), 1, &header) == want);
    CHECK(header.find(std::string(" ") + c.colour) != std::string::npos);
    CHECK(header.find("XCOLORRANGE") == std::string::npos);
  }
}

TEST_CASE("GREY16: Y4M Cmono16 and 16-bit PNG/PGM round trips keep every sample; the synthetic pattern scaled by 257") {
  const int w = 256, h = 16;
  const OwnedFrame f = synthetic(PixelFormat::kGREY16, w, h, 2);
  const OwnedFrame g = synthetic(PixelFormat::kGREY, w, h, 2);
  int bad = 0;
  for (size_t i = 0; i < size_t(w) * h; ++i) {
    uint16_t v;
    std::memcpy(&v, f.bytes.data() + 2 * i, 2);
    bad += v != g.bytes[i] * 257;
  }
  CHECK(bad == 0);
  // Y4M: written as Cmono16, read back as GREY16.
  const std::string path = temp_path() + ".y4m";
  {
    Y4MSink sink(path);
    sink.open(FrameFormat{eng::PixelFormat::kGray16, w, h}, 25);
    sink.write(eng::as_const(f.view), 0);
    CHECK(sink.colour() == "mono16");
    sink.close();  // the file appears at close(); a sink destroyed unclosed leaves none
  }
  Y4MSource src(path, SourceRequest{});
  src.start();
  CHECK(src.format() == PixelFormat::kGREY16);
  Frame fr;
  REQUIRE(src.acquire(fr, 100) == AcquireStatus::kFrame);
  CHECK(std::vector<uint8_t>(fr.plane[0], fr.plane[0] + f.bytes.size()) == f.bytes);
  src.stop();
  std::remove(path.c_str());
  // A 16-bit PNG sequence, written by the PNG sink and read by the image source as GREY16.
  char dir[] = "/tmp/qiwarp-g16-XXXXXX";
  REQUIRE(mkdtemp(dir));
  {
    PngSequenceSink png(dir);
    png.open(FrameFormat{eng::PixelFormat::kGray16, w, h}, 0);
    png.write(eng::as_const(f.view), 0);
  }
  ImageSequenceSource images(std::string(dir) + "/frame_00000.png", SourceRequest{}, 1);
  images.start();
  CHECK(images.format() == PixelFormat::kGREY16);
  REQUIRE(images.acquire(fr, 100) == AcquireStatus::kFrame);
  CHECK(std::vector<uint8_t>(fr.plane[0], fr.plane[0] + f.bytes.size()) == f.bytes);
  std::remove((std::string(dir) + "/frame_00000.png").c_str());
  rmdir(dir);
  // To 8 bits (V4L2 output without Y16): the high byte.
  FrameConverter to8;
  to8.prepare({eng::PixelFormat::kGray16, w, h}, eng::PixelFormat::kGray8);
  std::vector<uint8_t> g8(size_t(w) * h);
  to8.convert(eng::as_const(f.view), eng::packed_frame(eng::PixelFormat::kGray8, w, h, g8.data()));
  CHECK(g8 == g.bytes);  // v * 257 >> 8 == v
}

TEST_CASE("Y4M sink: a BGR24 frame writes exactly what the RGB24 frame wrote (C444 and C420mpeg2)") {
  const int w = 256, h = 32;
  const OwnedFrame rgb = synthetic(PixelFormat::kRGB24, w, h, 2);
  std::vector<uint8_t> bgr(rgb.bytes.size());
  for (size_t i = 0; i < bgr.size(); i += 3) bgr[i] = rgb.bytes[i + 2], bgr[i + 1] = rgb.bytes[i + 1], bgr[i + 2] = rgb.bytes[i];
  for (bool chroma420 : {false, true}) {
    std::vector<uint8_t> files[2];
    for (int k = 0; k < 2; ++k) {
      const std::string path = temp_path();
      Y4MSink sink(path, chroma420);
      const eng::PixelFormat f = k == 0 ? eng::PixelFormat::kRgb24 : eng::PixelFormat::kBgr24;
      sink.open(FrameFormat{f, w, h, YuvRange::kLimited}, 25);
      sink.write(eng::packed_frame(f, w, h, static_cast<const uint8_t*>(k == 0 ? rgb.bytes.data() : bgr.data())), 0);
      sink.close();
      files[k] = read_file(path);
      std::remove(path.c_str());
    }
    CHECK(files[0].size() > 100);
    CHECK(files[0] == files[1]);
  }
}

TEST_CASE("FrameConverter: YUV -> RGB within 2 LSB of the BT.601 definition (chroma repeated), exact reorders and copies") {
  const int w = 256, h = 48;
  for (YuvRange range : {YuvRange::kLimited, YuvRange::kFull}) {
    for (PixelFormat pf : {PixelFormat::kI420, PixelFormat::kNV12, PixelFormat::kYUYV}) {
      CAPTURE(pixel_format_name(pf));
      CAPTURE(range == YuvRange::kFull);
      const OwnedFrame f = synthetic(pf, w, h, 4);
      const eng::PixelFormat ef = f.view.format;
      // Y, U, V of pixel (x, y): its own luma, the chroma sample whose block holds it.
      auto yuv = [&](int x, int y, int c) -> int {
        const uint8_t* b = f.bytes.data();
        if (ef == eng::PixelFormat::kYuyv) return c == 0 ? b[size_t(y) * 2 * w + 2 * x] : b[size_t(y) * 2 * w + 4 * (x / 2) + (c == 1 ? 1 : 3)];
        if (c == 0) return b[size_t(y) * w + x];
        const size_t n = size_t(w) * h, ci = size_t(y / 2) * (w / 2) + x / 2;
        if (ef == eng::PixelFormat::kNv12) return b[n + 2 * ci + (c - 1)];
        return b[n + (c - 1) * n / 4 + ci];
      };
      for (eng::PixelFormat out : {eng::PixelFormat::kRgb24, eng::PixelFormat::kBgr24}) {
        FrameConverter conv;
        conv.prepare({ef, w, h, range}, out);
        std::vector<uint8_t> got(size_t(w) * h * 3);
        conv.convert(eng::as_const(f.view), eng::packed_frame(out, w, h, got.data()));
        int worst = 0;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            uint8_t want[3];
            yuv_to_rgb(yuv(x, y, 0), yuv(x, y, 1), yuv(x, y, 2), range, want);
            for (int c = 0; c < 3; ++c) {
              const int g = got[(size_t(y) * w + x) * 3 + (out == eng::PixelFormat::kRgb24 ? c : 2 - c)];
              worst = std::max(worst, std::abs(g - int(want[c])));
            }
          }
        CHECK(worst <= 2);
      }
      // To I420 and back to the format: exact for I420 / NV12 (plane moves).
      if (pf != PixelFormat::kYUYV) {
        FrameConverter a, b;
        a.prepare({ef, w, h, range}, eng::PixelFormat::kI420);
        b.prepare({eng::PixelFormat::kI420, w, h, range}, ef);
        std::vector<uint8_t> i420(f.bytes.size()), back(f.bytes.size());
        a.convert(eng::as_const(f.view), eng::packed_frame(eng::PixelFormat::kI420, w, h, i420.data()));
        b.convert(eng::packed_frame(eng::PixelFormat::kI420, w, h, static_cast<const uint8_t*>(i420.data())),
                  eng::packed_frame(ef, w, h, back.data()));
        CHECK(back == f.bytes);
      }
    }
  }
  // RGB24 <-> BGR24 swaps exactly.
  const OwnedFrame rgb = synthetic(PixelFormat::kRGB24, w, h, 1);
  FrameConverter swap;
  swap.prepare({eng::PixelFormat::kRgb24, w, h}, eng::PixelFormat::kBgr24);
  std::vector<uint8_t> bgr(rgb.bytes.size());
  swap.convert(eng::as_const(rgb.view), eng::packed_frame(eng::PixelFormat::kBgr24, w, h, bgr.data()));
  int bad = 0;
  for (size_t i = 0; i < bgr.size(); i += 3) bad += bgr[i] != rgb.bytes[i + 2] || bgr[i + 1] != rgb.bytes[i + 1] || bgr[i + 2] != rgb.bytes[i];
  CHECK(bad == 0);
  FrameConverter nope;
  CHECK_THROWS_AS(nope.prepare({eng::PixelFormat::kGray16, w, h}, eng::PixelFormat::kRgb24), std::invalid_argument);
  CHECK_THROWS_AS(nope.prepare({eng::PixelFormat::kRgb24, 255, h}, eng::PixelFormat::kI420), std::invalid_argument);
}
