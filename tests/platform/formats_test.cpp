// Pixel formats: BT.601 conversions against the floating-point definition, chroma upsampling at
// the positions each siting defines, encoder/decoder round trips.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "platform/frame_decoder.h"
#include "platform/pixel_format.h"

using namespace platform;

namespace {
// BT.601 in floating point (the independent expectation).
void yuv_to_rgb_double(double y, double u, double v, bool limited, double rgb[3]) {
  const double yy = limited ? (y - 16) * 255.0 / 219.0 : y;
  const double pb = limited ? (u - 128) * 255.0 / 224.0 : u - 128;
  const double pr = limited ? (v - 128) * 255.0 / 224.0 : v - 128;
  rgb[0] = yy + 1.402 * pr;
  rgb[1] = yy - 0.344136 * pb - 0.714136 * pr;
  rgb[2] = yy + 1.772 * pb;
}
double clamp255(double v) { return v < 0 ? 0 : v > 255 ? 255 : v; }
}  // namespace

TEST_CASE("names, sizes and packed layouts") {
  CHECK(parse_pixel_format("YUYV") == PixelFormat::kYUYV);
  CHECK(parse_pixel_format("gray") == PixelFormat::kGREY);
  CHECK(parse_pixel_format("mjpg") == PixelFormat::kMJPEG);
  CHECK(!parse_pixel_format("rgb565"));
  CHECK(parse_size("640x480") == Size{640, 480});
  CHECK(!parse_size("640x"));
  CHECK(!parse_size("0x480"));
  CHECK(!parse_size("640x480x3"));
  CHECK(packed_frame_bytes(PixelFormat::kNV12, 640, 480) == 640 * 480 * 3 / 2);
  CHECK(packed_frame_bytes(PixelFormat::kYUYV, 640, 480) == 640 * 480 * 2);
  CHECK(parse_chroma_siting("mpeg2") == ChromaSiting::kMpeg2);
}

TEST_CASE("BT.601 Y'CbCr -> RGB matches the floating-point matrix within 1 LSB") {
  for (bool limited : {true, false}) {
    int worst = 0;
    for (int y = 0; y < 256; y += 5)
      for (int u = 0; u < 256; u += 7)
        for (int v = 0; v < 256; v += 7) {
          uint8_t got[3];
          yuv_to_rgb(y, u, v, limited ? YuvRange::kLimited : YuvRange::kFull, got);
          double want[3];
          yuv_to_rgb_double(y, u, v, limited, want);
          for (int c = 0; c < 3; ++c)
            worst = std::max(worst, int(std::lround(std::fabs(got[c] - clamp255(want[c])) + 0.49)));
        }
    CHECK(worst <= 1);
  }
}

TEST_CASE("RGB -> Y'CbCr -> RGB round trip stays within 2 LSB for in-gamut colours") {
  int worst = 0;
  for (int r = 0; r < 256; r += 15)
    for (int g = 0; g < 256; g += 15)
      for (int b = 0; b < 256; b += 15) {
        uint8_t yuv[3], rgb[3];
        rgb_to_yuv(r, g, b, YuvRange::kLimited, yuv);
        yuv_to_rgb(yuv[0], yuv[1], yuv[2], YuvRange::kLimited, rgb);
        worst = std::max({worst, std::abs(int(rgb[0]) - r), std::abs(int(rgb[1]) - g), std::abs(int(rgb[2]) - b)});
      }
  CHECK(worst <= 2);
}

// NV12 whose chroma is a linear ramp in the chroma sample grid: the decoded colour at each luma
// pixel must be the ramp evaluated where that pixel sits in chroma coordinates, which the siting
// defines: MPEG-2 x_c = x/2, y_c = y/2 - 1/4; centre x_c = x/2 - 1/4, y_c = y/2 - 1/4; top-left x/2, y/2.
TEST_CASE("NV12 chroma is upsampled from the positions of its siting") {
  const int w = 16, h = 12, cw = 8, ch = 6;
  std::vector<uint8_t> buf(size_t(w) * h * 3 / 2);
  for (int i = 0; i < w * h; ++i) buf[size_t(i)] = 126;  // Y: mid grey
  auto ramp_u = [](double xc, double yc) { return 100 + 8 * xc + 2 * yc; };
  auto ramp_v = [](double xc, double yc) { return 120 + 1 * xc + 6 * yc; };
  for (int j = 0; j < ch; ++j)
    for (int i = 0; i < cw; ++i) {
      buf[size_t(w * h + j * w + 2 * i)] = uint8_t(std::lround(ramp_u(i, j)));
      buf[size_t(w * h + j * w + 2 * i + 1)] = uint8_t(std::lround(ramp_v(i, j)));
    }
  struct Case {
    ChromaSiting siting;
    double dx, dy;
  };
  for (Case c : {Case{ChromaSiting::kMpeg2, 0, -0.25}, Case{ChromaSiting::kCenter, -0.25, -0.25},
                 Case{ChromaSiting::kTopLeft, 0, 0}}) {
    CAPTURE(chroma_siting_name(c.siting));
    FrameDecoder dec;
    dec.prepare(PixelFormat::kNV12, {w, h}, {c.siting, YuvRange::kFull});
    Frame f;
    f.format = PixelFormat::kNV12;
    f.width = w;
    f.height = h;
    set_packed_planes(f, buf.data());
    rt_resample::Image<uint8_t> out(w, h, 3);
    dec.decode(f, out.view());
    double worst = 0;
    // Interior pixels (the ramp is not extended beyond the chroma grid's edge samples).
    for (int y = 2; y < h - 2; ++y)
      for (int x = 2; x < w - 2; ++x) {
        const double xc = x / 2.0 + c.dx, yc = y / 2.0 + c.dy;
        double want[3];
        yuv_to_rgb_double(126, ramp_u(xc, yc), ramp_v(xc, yc), false, want);
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(out.view().at(x, y, k) - clamp255(want[k])));
      }
    CHECK(worst <= 2.5);  // chroma rounding (0.5) times the matrix gain (1.772) + RGB rounding
  }
}

TEST_CASE("YUYV: even pixels take their own chroma, odd pixels the mean of both neighbours") {
  const int w = 8, h = 2;
  std::vector<uint8_t> buf(size_t(w) * h * 2);
  for (int y = 0; y < h; ++y)
    for (int i = 0; i < w / 2; ++i) {
      uint8_t* p = &buf[size_t(y * w * 2 + 4 * i)];
      p[0] = p[2] = 128;
      p[1] = uint8_t(96 + 16 * i);  // U
      p[3] = 128;                   // V
    }
  FrameDecoder dec;
  dec.prepare(PixelFormat::kYUYV, {w, h}, {ChromaSiting::kMpeg2, YuvRange::kFull});
  Frame f;
  f.format = PixelFormat::kYUYV;
  f.width = w;
  f.height = h;
  set_packed_planes(f, buf.data());
  rt_resample::Image<uint8_t> out(w, h, 3);
  dec.decode(f, out.view());
  for (int x = 0; x < w - 1; ++x) {
    const double u = x % 2 ? 96 + 16 * (x / 2) + 8 : 96 + 16 * (x / 2);
    double want[3];
    yuv_to_rgb_double(128, u, 128, false, want);
    CHECK(std::fabs(out.view().at(x, 0, 2) - clamp255(want[2])) <= 1.0);
  }
}

TEST_CASE("encode then decode reproduces the image for every YUV format") {
  const int w = 32, h = 16;
  rt_resample::Image<uint8_t> img(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {  // smooth content: chroma subsampling loses little
      img.view().at(x, y, 0) = uint8_t(40 + 5 * x);
      img.view().at(x, y, 1) = uint8_t(60 + 8 * y);
      img.view().at(x, y, 2) = uint8_t(200 - 3 * x - 2 * y);
    }
  for (PixelFormat pf : {PixelFormat::kRGB24, PixelFormat::kBGR24, PixelFormat::kYUV444, PixelFormat::kYUYV,
                         PixelFormat::kNV12, PixelFormat::kI420}) {
    CAPTURE(pixel_format_name(pf));
    FrameEncoder enc;
    enc.prepare({w, h, 3}, pf);
    std::vector<uint8_t> buf(enc.frame_bytes());
    enc.encode(img.view(), buf.data());
    FrameDecoder dec;
    dec.prepare(pf, {w, h});
    Frame f;
    f.format = pf;
    f.width = w;
    f.height = h;
    set_packed_planes(f, buf.data());
    rt_resample::Image<uint8_t> back(w, h, 3);
    dec.decode(f, back.view());
    int worst = 0;
    for (int y = 1; y < h - 1; ++y)
      for (int x = 1; x < w - 1; ++x)
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(back.view().at(x, y, c) - img.view().at(x, y, c)));
    CHECK(worst <= (pf == PixelFormat::kRGB24 || pf == PixelFormat::kBGR24 ? 0 : 3));
  }
}

TEST_CASE("odd sizes are refused where the format needs even ones") {
  FrameDecoder dec;
  CHECK_THROWS_AS(dec.prepare(PixelFormat::kYUYV, {33, 10}), std::invalid_argument);
  FrameEncoder enc;
  CHECK_THROWS_AS(enc.prepare({33, 10, 3}, PixelFormat::kNV12), std::invalid_argument);
}

#include <turbojpeg.h>

TEST_CASE("MJPEG frames decode through libturbojpeg; a corrupt frame is an error, not a crash") {
  const int w = 64, h = 48;
  rt_resample::Image<uint8_t> img(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      img.view().at(x, y, 0) = uint8_t(4 * x);
      img.view().at(x, y, 1) = uint8_t(5 * y);
      img.view().at(x, y, 2) = 128;
    }
  tjhandle enc = tjInitCompress();
  unsigned char* jpeg = nullptr;
  unsigned long size = 0;
  REQUIRE(tjCompress2(enc, img.samples().data(), w, 0, h, TJPF_RGB, &jpeg, &size, TJSAMP_444, 98, 0) == 0);
  FrameDecoder dec;
  dec.prepare(PixelFormat::kMJPEG, {w, h});
  Frame f;
  f.format = PixelFormat::kMJPEG;
  f.width = w;
  f.height = h;
  f.plane[0] = jpeg;
  f.bytes_used = size;
  rt_resample::Image<uint8_t> out(w, h, 3);
  dec.decode(f, out.view());
  int worst = 0;
  for (size_t i = 0; i < out.samples().size(); ++i) worst = std::max(worst, std::abs(out.samples()[i] - img.samples()[i]));
  CHECK(worst <= 6);  // quality 98 on smooth content
  std::vector<uint8_t> broken(jpeg, jpeg + size / 3);
  f.plane[0] = broken.data();
  f.bytes_used = broken.size() > 20 ? 20 : broken.size();
  CHECK_THROWS_AS(dec.decode(f, out.view()), std::runtime_error);
  FrameDecoder other;
  other.prepare(PixelFormat::kMJPEG, {32, 32});  // the stream says 32x32, the frame is 64x48
  f.plane[0] = jpeg;
  f.bytes_used = size;
  f.width = f.height = 32;
  CHECK_THROWS_AS(other.decode(f, out.view()), std::exception);
  tjFree(jpeg);
  tjDestroy(enc);
}

TEST_CASE("MJPEG: a frame of more than 500 progressive scans is refused, on both decode paths") {
  const int w = 64, h = 48;
  rt_resample::Image<uint8_t> img(w, h, 3);
  for (size_t i = 0; i < img.samples().size(); ++i) img.samples()[i] = uint8_t(i * 7);
  tjhandle enc = tjInitCompress();
  unsigned char* jpeg = nullptr;
  unsigned long size = 0;
  REQUIRE(tjCompress2(enc, img.samples().data(), w, 0, h, TJPF_RGB, &jpeg, &size, TJSAMP_420, 90,
                      TJFLAG_PROGRESSIVE) == 0);
  const std::string good(reinterpret_cast<char*>(jpeg), size);
  tjFree(jpeg);
  tjDestroy(enc);
  // The last scan repeated 600 times before EOI: libjpeg only warns about the bogus progression
  // and would decode all of them (a frame costing seconds); the decoder stops at 500.
  const std::size_t last_scan = good.rfind("\xFF\xDA");
  REQUIRE(last_scan != std::string::npos);
  REQUIRE(good.compare(good.size() - 2, 2, "\xFF\xD9") == 0);
  const std::string scan = good.substr(last_scan, good.size() - 2 - last_scan);
  std::string many = good.substr(0, good.size() - 2);
  for (int i = 0; i < 600; ++i) many += scan;
  many += "\xFF\xD9";
  Frame f;
  f.format = PixelFormat::kMJPEG;
  f.width = w;
  f.height = h;
  f.plane[0] = reinterpret_cast<const uint8_t*>(good.data());
  f.bytes_used = good.size();
  FrameDecoder dec;
  dec.prepare(PixelFormat::kMJPEG, {w, h});
  rt_resample::Image<uint8_t> out(w, h, 3);
  CHECK_NOTHROW(dec.decode(f, out.view()));  // the progressive frame itself decodes
  FrameDecoder live;
  live.prepare_working(PixelFormat::kMJPEG, {w, h});
  std::vector<uint8_t> work(rt_resample::engine::packed_frame_bytes(live.working_format().format, w, h));
  const auto work_view = rt_resample::engine::packed_frame(live.working_format().format, w, h, work.data());
  CHECK_NOTHROW(live.decode(f, work_view));
  f.plane[0] = reinterpret_cast<const uint8_t*>(many.data());
  f.bytes_used = many.size();
  CHECK_THROWS_AS(dec.decode(f, out.view()), std::runtime_error);
  CHECK_THROWS_AS(live.decode(f, work_view), std::runtime_error);
}

TEST_CASE("the table-driven decoders compute exactly yuv_to_rgb of the sited chroma") {
  const int w = 18, h = 6;
  std::vector<uint8_t> yuyv(size_t(w) * h * 2);
  uint32_t seed = 12345;
  for (auto& b : yuyv) b = uint8_t((seed = seed * 1664525u + 1013904223u) >> 24);
  for (YuvRange range : {YuvRange::kLimited, YuvRange::kFull}) {
    FrameDecoder dec;
    dec.prepare(PixelFormat::kYUYV, {w, h}, {ChromaSiting::kMpeg2, range});
    Frame f;
    f.format = PixelFormat::kYUYV;
    f.width = w;
    f.height = h;
    set_packed_planes(f, yuyv.data());
    rt_resample::Image<uint8_t> out(w, h, 3);
    dec.decode(f, out.view());
    int mismatches = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const uint8_t* p = &yuyv[size_t(y) * w * 2 + size_t(x / 2) * 4];
        const uint8_t* q = x / 2 + 1 < w / 2 ? p + 4 : p;
        const int u = x % 2 ? (p[1] + q[1] + 1) / 2 : p[1], v = x % 2 ? (p[3] + q[3] + 1) / 2 : p[3];
        uint8_t want[3];
        yuv_to_rgb(p[x % 2 ? 2 : 0], u, v, range, want);
        for (int c = 0; c < 3; ++c) mismatches += out.view().at(x, y, c) != want[c];
      }
    CHECK(mismatches == 0);
  }
}
