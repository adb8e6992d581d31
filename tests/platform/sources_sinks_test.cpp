// Sources and sinks against files and real device nodes of this machine: V4L2 errors (no such
// device, not a V4L2 node), Y4M round trips, image sequences, the PNG sink's overwrite rule, warp
// maps and the calibration size check, libcamera without a camera.
#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "platform/image_file.h"
#include "platform/image_sources.h"
#include "platform/libcamera_cameras.h"
#include "platform/libcamera_source.h"
#include "platform/synthetic_source.h"
#include "platform/v4l2_capture.h"
#include "platform/v4l2_output.h"
#include "platform/warp_processor.h"
#include "platform/y4m.h"

using namespace platform;

namespace {
// A fresh directory, removed with everything in it when the test case ends.
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/qiwarp-platform-XXXXXX";
    const char* d = mkdtemp(tmpl);
    REQUIRE(d);
    path = d;
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  operator const std::string&() const { return path; }
};
SourceErrorKind start_error(FrameSource& s) {
  try {
    s.start();
  } catch (const SourceError& e) {
    INFO(e.what());
    return e.kind();
  }
  FAIL("start() did not throw");
  return SourceErrorKind::kIo;
}
rt_resample::Image<uint8_t> synthetic_frame(Size size, uint64_t n) {
  rt_resample::Image<uint8_t> img(size.width, size.height, 3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      for (int c = 0; c < 3; ++c) img.view().at(x, y, c) = synthetic_pattern_value(x, y, c, n);
  return img;
}
}  // namespace

TEST_CASE("V4L2: a missing node and a non-V4L2 node are clear errors") {
  V4L2Capture missing("/dev/video-qiwarp-none", SourceRequest{});
  CHECK(start_error(missing) == SourceErrorKind::kNoDevice);
  V4L2Capture not_v4l2("/dev/null", SourceRequest{});
  CHECK(start_error(not_v4l2) == SourceErrorKind::kNoDevice);
  V4L2Output out("/dev/video-qiwarp-none");
  CHECK_THROWS_AS(out.open({64, 64, 3}, 30), SinkError);
  CHECK(!describe_v4l2_devices().empty());
}

TEST_CASE("Y4M: sink output reads back through the Y4M source") {
  const TempDir tmp;
  const std::string& dir = tmp;
  const Size size{320, 32};
  for (bool grey : {false, true}) {
    CAPTURE(grey);
    const std::string path = dir + (grey ? "/g.y4m" : "/c.y4m");
    {
      Y4MSink sink(path);
      sink.open({size.width, size.height, grey ? 1 : 3}, 25);
      for (uint64_t n = 0; n < 3; ++n) {
        auto rgb = synthetic_frame(size, n);
        rt_resample::Image<uint8_t> g(size.width, size.height, 1);
        for (int y = 0; y < size.height; ++y)
          for (int x = 0; x < size.width; ++x) g.view().at(x, y) = rgb.view().at(x, y, 1);
        if (grey) sink.write(g.view(), n);
        else sink.write(rgb.view(), n);
      }
      sink.close();
      Y4MSink again(path);
      CHECK_THROWS_WITH_AS(again.open({size.width, size.height, 3}, 25),
                           doctest::Contains("exists; pass --overwrite to replace it"), SinkError);  // kept
    }
    {
      // Unclosed (a failed run: abort(), or the destructor) leaves no file and no temporary file;
      // with overwrite the earlier file is replaced only at close().
      auto read_file = [](const std::string& p) {
        std::ifstream f(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(f), {});
      };
      const auto before = read_file(path);
      {
        Y4MSink replace(path, false, true);
        replace.open({size.width, size.height, 3}, 25);
        replace.write(synthetic_frame(size, 7).view(), 0);
        CHECK(read_file(path) == before);  // still the earlier file while writing
      }
      CHECK(read_file(path) == before);
      const std::string fresh = dir + "/fresh.y4m";
      {
        Y4MSink never(fresh);
        never.open({size.width, size.height, 3}, 25);
        never.write(synthetic_frame(size, 1).view(), 0);
        never.abort();
      }
      CHECK_FALSE(std::filesystem::exists(fresh));
      for (const auto& e : std::filesystem::directory_iterator(dir))
        CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
    }
    Y4MSource src(path, SourceRequest{});
    src.start();
    CHECK(src.size() == size);
    CHECK(src.format() == (grey ? PixelFormat::kGREY : PixelFormat::kYUV444));
    FrameDecoder dec;
    dec.prepare(src.format(), size);
    rt_resample::Image<uint8_t> back(size.width, size.height, grey ? 1 : 3);
    for (uint64_t n = 0; n < 3; ++n) {
      Frame f;
      REQUIRE(src.acquire(f, 100) == AcquireStatus::kFrame);
      dec.decode(f, back.view());
      CHECK(read_synthetic_frame_number(&back.view().at(0, 3), size.width, grey ? 1 : 3) == int64_t(n));
      int worst = 0;
      for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
          for (int c = 0; c < (grey ? 1 : 3); ++c)
            worst = std::max(worst, std::abs(back.view().at(x, y, c) - synthetic_pattern_value(x, y, grey ? 1 : c, n)));
      CHECK(worst <= (grey ? 0 : 2));  // 4:4:4 limited range: quantisation only
    }
    Frame f;
    CHECK(src.acquire(f, 100) == AcquireStatus::kEnd);
  }
}

TEST_CASE("Y4M header parsing: 4:2:0 sitings, mono, rejects what it cannot read") {
  CHECK(Y4MHeader::parse("YUV4MPEG2 W64 H32 F30000:1001 Ip A1:1 C420mpeg2").siting == ChromaSiting::kMpeg2);
  CHECK(Y4MHeader::parse("YUV4MPEG2 W64 H32 F30:1").format == PixelFormat::kI420);
  CHECK(Y4MHeader::parse("YUV4MPEG2 W64 H32 F30:1 Cmono").format == PixelFormat::kGREY);
  CHECK(Y4MHeader::parse("YUV4MPEG2 W64 H32 F30000:1001").fps == doctest::Approx(29.97).epsilon(0.001));
  CHECK_THROWS(Y4MHeader::parse("YUV4MPEG2 W64 H32 F30:1 C422"));
  CHECK_THROWS(Y4MHeader::parse("YUV4MPEG2 W64 H32 It"));
  CHECK_THROWS(Y4MHeader::parse("P6 64 32"));
  Y4MSource missing("/nonexistent/x.y4m", SourceRequest{});
  CHECK(start_error(missing) == SourceErrorKind::kNoDevice);
}

TEST_CASE("image sequence source and PNG sink") {
  const TempDir tmp;
  const std::string& dir = tmp;
  const Size size{256, 16};
  PngSequenceSink sink(dir + "/f_%03d.png");
  sink.open({size.width, size.height, 3}, 0);
  for (uint64_t n = 0; n < 4; ++n) sink.write(synthetic_frame(size, n).view(), n);
  CHECK(sink.written() == 4);
  PngSequenceSink refuse(dir + "/f_%03d.png");
  CHECK_THROWS_AS(refuse.open({size.width, size.height, 3}, 0), SinkError);
  PngSequenceSink bad(dir + "/no-pattern.png");
  CHECK_THROWS_AS(bad.open({size.width, size.height, 3}, 0), SinkError);

  ImageSequenceSource seq(dir + "/f_%03d.png", SourceRequest{}, 1);
  seq.start();
  CHECK(seq.size() == size);
  for (uint64_t n = 0; n < 4; ++n) {
    Frame f;
    REQUIRE(seq.acquire(f, 100) == AcquireStatus::kFrame);
    int mismatches = 0;
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x)
        for (int c = 0; c < 3; ++c) mismatches += f.plane[0][y * f.stride[0] + 3 * x + c] != synthetic_pattern_value(x, y, c, n);
    CHECK(mismatches == 0);
  }
  Frame f;
  CHECK(seq.acquire(f, 100) == AcquireStatus::kEnd);

  ImageSequenceSource still(dir + "/f_002.png", SourceRequest{}, 3);
  still.start();
  int frames = 0;
  while (still.acquire(f, 100) == AcquireStatus::kFrame) ++frames;
  CHECK(frames == 3);
  ImageSequenceSource dir_src(dir, SourceRequest{}, 1);
  dir_src.start();
  CHECK(dir_src.describe().find("4 images") != std::string::npos);
  ImageSequenceSource none(dir + "/missing.png", SourceRequest{}, 1);
  CHECK(start_error(none) == SourceErrorKind::kNoDevice);
}

TEST_CASE("warp maps: the bundled calibration, the size check, --warp parsing") {
  const std::string calib = bundled_calibration_path();
  REQUIRE(!calib.empty());
  std::string desc;
  const auto map = build_warp_map(WarpSpec::parse("undistort"), "", {1280, 720}, &desc);
  CHECK(map.width == 1280);
  CHECK(map.height == 720);
  CHECK(desc.find("pinhole 5") != std::string::npos);
  // The principal point maps to itself; a corner is pulled inwards (barrel lens, k1 < 0).
  const size_t centre = size_t(360) * 1280 + 640;
  CHECK(map.x[centre] == doctest::Approx(640).epsilon(0.001));
  CHECK(map.x[0] > 0.0);
  try {
    build_warp_map(WarpSpec::parse("undistort"), calib, {640, 480}, nullptr);
    FAIL("a 1280x720 calibration was accepted for a 640x480 stream");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    CHECK(m.find("1280x720") != std::string::npos);
    CHECK(m.find("640x480") != std::string::npos);
  }
  const auto rot = build_warp_map(WarpSpec::parse("rotate:90"), "", {101, 101}, nullptr);
  CHECK(rot.x[size_t(50) * 101 + 50] == doctest::Approx(50));
  const auto rs = build_warp_map(WarpSpec::parse("resize:50x40"), "", {100, 80}, nullptr);
  CHECK(rs.width == 50);
  CHECK(rs.x[0] == doctest::Approx(0.5));
  CHECK_THROWS_AS(WarpSpec::parse("rotate"), std::invalid_argument);
  CHECK_THROWS_AS(WarpSpec::parse("affine:1,2,3"), std::invalid_argument);
  CHECK_THROWS_AS(WarpSpec::parse("spin:3"), std::invalid_argument);
  CHECK_THROWS_AS(WarpSpec::parse("translate:1,x"), std::invalid_argument);
}

TEST_CASE("libcamera: the manager starts; without a camera the source says so clearly") {
  REQUIRE(have_libcamera());
  const auto ids = list_libcamera_cameras();
  LibcameraSource src("", SourceRequest{});
  if (ids.empty()) {
    try {
      src.start();
      FAIL("start() succeeded without a camera");
    } catch (const SourceError& e) {
      CHECK(e.kind() == SourceErrorKind::kNoDevice);
      CHECK(std::string(e.what()).find("no camera") != std::string::npos);
    }
  }
  LibcameraSource named("qiwarp-no-such-camera", SourceRequest{});
  CHECK(start_error(named) == SourceErrorKind::kNoDevice);
}
