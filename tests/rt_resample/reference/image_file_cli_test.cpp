// Image files (PNG 8/16, JPEG, PGM/PPM, PFM) and the rt-warp command line: round trips, exact
// results of simple warps, a clear error with a non-zero exit for every kind of bad input, and the
// engine path (the default) against the double reference path (--reference) evaluated at the
// positions the engine samples.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "platform/image_file.h"
#include "rt_resample/camera_model.h"
#include "rt_resample/engine/static_map.h"
#include "rt_resample/image_convert.h"
#include "rt_resample/kernels.h"
#include "rt_resample/reference.h"
#include "rt_resample/warps.h"

using namespace rt_resample;

namespace {

const std::string kDir = "/tmp/qiwarp_cli_" + std::to_string(::getpid());
const std::string kData = QIWARP_TEST_DATA_DIR;

struct Dir {
  Dir() { REQUIRE(std::system(("mkdir -p " + kDir).c_str()) == 0); }
  ~Dir() { (void)std::system(("rm -rf " + kDir).c_str()); }
};

struct Run {
  int status;
  std::string err;
};

Run rt_warp(const std::string& args) {
  const std::string err = kDir + "/stderr.txt";
  // --overwrite: the cases rerun into the same outputs (the rule itself: tests/cli/output_rules.cmake).
  const std::string flags = args.empty() ? " " : " --overwrite ";  // "": the no-arguments case
  const int rc = std::system((std::string(RT_WARP_EXE) + flags + args + " >/dev/null 2>" + err).c_str());
  std::ifstream f(err);
  std::stringstream ss;
  ss << f.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void write_raw(const std::string& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f << bytes;
}

Image<uint8_t> test_u8(int w, int h, int c) {
  Image<uint8_t> img(w, h, c);
  for (std::size_t i = 0; i < img.samples().size(); ++i) img.samples()[i] = uint8_t((i * 37 + i / 7) & 255);
  return img;
}

template <typename T>
double max_abs_diff(const std::vector<T>& a, const std::vector<T>& b) {
  REQUIRE(a.size() == b.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::fmax(worst, std::fabs(double(a[i]) - double(b[i])));
  return worst;
}

// A photo-like test image: smooth gradients, a few hard edges and fine texture.
Image<uint8_t> photo_u8(int w, int h, int c) {
  Image<uint8_t> img(w, h, c);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k) {
        double v = 128 + 90 * std::sin(0.07 * x + 0.05 * y + k) * std::cos(0.04 * y - 0.03 * k * x);
        if ((x / 11 + y / 9 + k) % 5 == 0) v = 0.3 * v + 150;
        v += 12 * std::sin(1.3 * x + 0.7 * y * (k + 1));
        img.view().at(x, y, k) = uint8_t(std::lround(std::fmin(255, std::fmax(0, v))));
      }
  return img;
}

// What the engine must produce: the double reference path evaluated at the engine's quantized
// positions of `map` (positions rounded to 1/256 px as engine::StaticMap does), rounded to 8 bits.
Image<uint8_t> reference_at_engine_positions(const Image<uint8_t>& in, const CoordMap& map, const KernelDef& k,
                                             BorderSpec border) {
  const engine::PlaneLayout layout = engine::plane_layout_for(in.width(), in.height(), k.support, &map);
  const CoordMap q = engine::StaticMap(map, k.support, layout, border).quantized_positions();
  Image<double> c = convert_image<double>(in.view());
  reference::prefilter(c.view(), k, border);
  Image<double> out(map.width, map.height, in.channels());
  reference::resample(c.view(), q, k, border, out.view());
  return convert_image<uint8_t>(ImageView<const double>(out.view()));
}

}  // namespace

TEST_CASE("image files round-trip every format and sample type exactly") {
  Dir d;
  for (int c : {1, 2, 3, 4}) {
    const auto img = test_u8(13, 7, c);
    platform::write_image(kDir + "/a.png", img.view());
    const auto back = platform::read_image(kDir + "/a.png");
    REQUIRE(back.format == platform::SampleFormat::kU8);
    CHECK(back.u8.samples() == img.samples());
    CHECK(back.channels() == c);
  }
  Image<uint16_t> w16(9, 5, 3);
  for (std::size_t i = 0; i < w16.samples().size(); ++i) w16.samples()[i] = uint16_t(i * 1021 + 3);
  for (const char* ext : {".png", ".ppm"}) {
    platform::write_image(kDir + "/b" + ext, w16.view());
    const auto back = platform::read_image(kDir + "/b" + ext);
    REQUIRE(back.format == platform::SampleFormat::kU16);
    CHECK(back.u16.samples() == w16.samples());
  }
  const auto g = test_u8(6, 4, 1);
  platform::write_image(kDir + "/g.pgm", g.view());
  CHECK(platform::read_image(kDir + "/g.pgm").u8.samples() == g.samples());
  Image<float> f(5, 3, 3);
  for (std::size_t i = 0; i < f.samples().size(); ++i) f.samples()[i] = float(i) * -13.25f + 300.5f;
  platform::write_image(kDir + "/f.pfm", f.view());
  const auto fb = platform::read_image(kDir + "/f.pfm");
  REQUIRE(fb.format == platform::SampleFormat::kF32);
  CHECK(fb.f32.samples() == f.samples());  // unclipped, rows in the right order
  CHECK(fb.f32.view().at(0, 0, 0) == 300.5f);
}

TEST_CASE("image files: unreadable, truncated or unsupported input is refused with the reason") {
  Dir d;
  auto why = [](const std::string& p) -> std::string {
    try {
      platform::read_image(p);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  };
  CHECK(why(kDir + "/missing.png").find("cannot open") != std::string::npos);
  write_raw(kDir + "/empty.png", "");
  CHECK(why(kDir + "/empty.png").find("empty") != std::string::npos);
  platform::write_image(kDir + "/ok.png", test_u8(64, 64, 3).view());
  const std::string png = slurp(kDir + "/ok.png");
  write_raw(kDir + "/cut.png", png.substr(0, png.size() / 2));
  CHECK(why(kDir + "/cut.png").find("bad PNG") != std::string::npos);
  write_raw(kDir + "/cut.pgm", "P5\n4 4\n255\nabc");
  CHECK(why(kDir + "/cut.pgm").find("truncated") != std::string::npos);
  write_raw(kDir + "/zero.pgm", "P5\n0 4\n255\n");
  CHECK(why(kDir + "/zero.pgm").find("empty") != std::string::npos);
  write_raw(kDir + "/huge.pgm", "P5\n4000000000 4000000000\n255\n");
  CHECK(why(kDir + "/huge.pgm").find("too large") != std::string::npos);
  write_raw(kDir + "/cut.pfm", "Pf\n3 3\n-1.0\n12345678");
  CHECK(why(kDir + "/cut.pfm").find("truncated") != std::string::npos);
  write_raw(kDir + "/text.png", "hello");
  CHECK(why(kDir + "/text.png").find("not a PNG") != std::string::npos);
  // A failing write leaves an existing file untouched.
  write_raw(kDir + "/keep.png", "precious");
  Image<float> f(2, 2, 1);
  CHECK_THROWS_AS(platform::write_image(kDir + "/keep.png", f.view()), std::runtime_error);
  CHECK_THROWS_AS(platform::write_image(kDir + "/x.tif", test_u8(2, 2, 1).view()), std::runtime_error);
  CHECK_THROWS_AS(platform::write_image(kDir + "/x.jpg", Image<uint16_t>(2, 2, 1).view()), std::runtime_error);
  CHECK_THROWS_AS(platform::write_image(kDir + "/x.jpg", test_u8(2, 2, 4).view()), std::runtime_error);
  CHECK_THROWS_AS(platform::write_image(kDir + "/x.pgm", test_u8(2, 2, 3).view()), std::runtime_error);
  CHECK(slurp(kDir + "/keep.png") == "precious");
}

TEST_CASE("rt-warp: exact results for simple warps, unclipped repeats, kernel listing") {
  Dir d;
  const std::string in = kDir + "/in.pgm";
  const auto img = test_u8(24, 16, 1);
  platform::write_image(in, img.view());
  // Integer translation with an interpolating kernel: out(x) = in(x - 3).
  REQUIRE(rt_warp("--quiet --kernel bspline3 --translate 3,0 " + in + " " + kDir + "/t.pgm").status == 0);
  const auto t = platform::read_image(kDir + "/t.pgm");
  REQUIRE(t.width() == 24);
  for (int y = 0; y < 16; ++y)
    for (int x = 3; x < 24; ++x) CHECK(t.u8.view().at(x, y) == img.view().at(x - 3, y));
  // Four 90-degree turns of a square image in one run, unquantized between steps, return the input
  // (PFM output, unclipped).
  const auto sq = test_u8(17, 17, 1);
  platform::write_image(kDir + "/sq.pgm", sq.view());
  REQUIRE(rt_warp("--quiet --kernel bspline3 --rotate 90 --repeat 4 " + kDir + "/sq.pgm " + kDir + "/r.pfm").status == 0);
  const auto r = platform::read_image(kDir + "/r.pfm");
  REQUIRE(r.format == platform::SampleFormat::kF32);
  double worst = 0;
  for (std::size_t i = 0; i < r.f32.samples().size(); ++i) worst = std::fmax(worst, std::fabs(r.f32.samples()[i] - sq.samples()[i]));
  CHECK(worst < 1e-3);
  // Resize down with antialiasing: a constant image stays constant, the size is right.
  Image<uint8_t> flat(40, 30, 3);
  for (auto& v : flat.samples()) v = 77;
  platform::write_image(kDir + "/flat.ppm", flat.view());
  REQUIRE(rt_warp("--quiet --resize 13x7 " + kDir + "/flat.ppm " + kDir + "/small.png").status == 0);
  const auto s = platform::read_image(kDir + "/small.png");
  CHECK(s.width() == 13);
  CHECK(s.height() == 7);
  for (auto v : s.u8.samples()) CHECK(v == 77);
  // Undistortion with the bundled calibration (512x512) and a constant border.
  Image<uint8_t> big(512, 512, 1);
  for (auto& v : big.samples()) v = 200;
  platform::write_image(kDir + "/big.png", big.view());
  const Run u = rt_warp("--undistort " + kData + "/calib/pinhole5_512.yml --border constant --fill 0 " + kDir +
                        "/big.png " + kDir + "/und.png");
  CHECK(u.status == 0);
  CHECK(u.err.find("pinhole") != std::string::npos);
  const auto und = platform::read_image(kDir + "/und.png");
  CHECK(und.u8.view().at(256, 256) == 200);  // the centre is undistorted
  const Run fe = rt_warp("--undistort " + kData + "/calib/ros_equidistant_512.yaml " + kDir + "/big.png " + kDir + "/fe.png");
  CHECK(fe.status == 0);
  CHECK(fe.err.find("fisheye") != std::string::npos);
  // The projective options agree: H = 2 I is the identity, --affine with a pure shift is --translate,
  // and a rotation by 30 then -30 degrees composes to (nearly) the identity.
  REQUIRE(rt_warp("--quiet --kernel bspline3 --homography 2,0,0,0,2,0,0,0,2 " + in + " " + kDir + "/h.pgm").status == 0);
  CHECK(platform::read_image(kDir + "/h.pgm").u8.samples() == img.samples());
  REQUIRE(rt_warp("--quiet --affine 1,0,2.5,0,1,-1.25 " + in + " " + kDir + "/a.pfm").status == 0);
  REQUIRE(rt_warp("--quiet --translate 2.5,-1.25 " + in + " " + kDir + "/b.pfm").status == 0);
  CHECK(platform::read_image(kDir + "/a.pfm").f32.samples() == platform::read_image(kDir + "/b.pfm").f32.samples());
  REQUIRE(rt_warp("--quiet --reference --kernel bspline3 --rotate 30 --rotate -30 " + in + " " + kDir + "/rr.pgm").status == 0);
  CHECK(platform::read_image(kDir + "/rr.pgm").u8.samples() == img.samples());  // one resampling, composed map
  // The engine rounds positions to 1/256 px, with the first tap from the exact position: a
  // composed position 1e-15 below an integer is sampled at 1/256 px below it, within 1 level.
  REQUIRE(rt_warp("--quiet --kernel bspline3 --rotate 30 --rotate -30 " + in + " " + kDir + "/rre.pgm").status == 0);
  CHECK(max_abs_diff(platform::read_image(kDir + "/rre.pgm").u8.samples(), img.samples()) <= 1);
  // 16-bit in, 16-bit out by default; --depth 8 scales the range down.
  Image<uint16_t> deep(12, 4, 1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 12; ++x) deep.view().at(x, y) = uint16_t(x * 5000 + y * 7);
  platform::write_image(kDir + "/deep.png", deep.view());
  REQUIRE(rt_warp("--quiet --kernel bspline1 --translate 1,0 " + kDir + "/deep.png " + kDir + "/deep2.png").status == 0);
  const auto d2 = platform::read_image(kDir + "/deep2.png");
  REQUIRE(d2.format == platform::SampleFormat::kU16);
  for (int x = 1; x < 12; ++x) CHECK(d2.u16.view().at(x, 2) == deep.view().at(x - 1, 2));
  REQUIRE(rt_warp("--quiet --depth 8 " + kDir + "/deep.png " + kDir + "/shallow.pgm").status == 0);
  const auto sh = platform::read_image(kDir + "/shallow.pgm");
  REQUIRE(sh.format == platform::SampleFormat::kU8);
  CHECK(sh.u8.view().at(11, 0) == 214);  // 55000 * 255 / 65535 = 214.0
  // --remap with a PFM map: a horizontal flip of a 5x3 crop.
  Image<float> flip(5, 3, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) flip.view().at(x, y, 0) = float(4 - x), flip.view().at(x, y, 1) = float(y + 2);
  platform::write_image(kDir + "/flip.pfm", flip.view());
  REQUIRE(rt_warp("--quiet --kernel bspline3 --remap " + kDir + "/flip.pfm " + in + " " + kDir + "/flip.pgm").status == 0);
  const auto fl = platform::read_image(kDir + "/flip.pgm");
  REQUIRE(fl.width() == 5);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) CHECK(fl.u8.view().at(x, y) == img.view().at(4 - x, y + 2));
  const Run list = rt_warp("--list-kernels >&2");
  CHECK(list.status == 0);
}

TEST_CASE("rt-warp: bad input gives a clear message and a non-zero exit") {
  Dir d;
  const std::string in = kDir + "/in.pgm", out = kDir + "/out.png";
  platform::write_image(in, test_u8(8, 8, 1).view());
  struct Case {
    std::string args;
    int status;
    const char* says;
  } cases[] = {
      {"", 2, "missing IN and OUT"},
      {"--frobnicate " + in + " " + out, 2, "unknown option"},
      {kDir + "/nope.png " + out, 1, "cannot open"},
      {in + " " + in, 2, "refusing to overwrite"},
      {in + " " + kDir + "/out.tiff", 1, "unknown image format"},
      {"--kernel nosuch " + in + " " + out, 2, "unknown kernel 'nosuch'"},
      {"--rotate abc " + in + " " + out, 2, "wants a finite number"},
      {"--translate nan,1 " + in + " " + out, 2, "wants a finite number"},
      {"--translate 1 " + in + " " + out, 2, "needs 2"},
      {"--resize 0x10 " + in + " " + out, 2, "positive"},
      {"--resize 99999999x99999999 " + in + " " + out, 2, "too large"},
      {"--resize 20000x20000 " + in + " " + out, 2, "too large"},
      {"--affine 1,2,0,2,4,0 " + in + " " + out, 1, "singular"},
      {"--homography 0,0,0,0,0,0,0,0,0 " + in + " " + out, 1, "singular"},
      {"--border mirror " + in + " " + out, 2, "--border"},
      {"--border clamp --fill 3 " + in + " " + out, 2, "--border constant"},  // constant is the default
      {"--repeat 0 " + in + " " + out, 2, "--repeat"},
      {"--undistort " + kData + "/calib/singular.yml " + in + " " + out, 1, "singular"},
      {"--undistort " + kData + "/calib/truncated.yml " + in + " " + out, 1, "line"},
      {"--undistort " + kData + "/calib/pinhole5_512.yml " + in + " " + out, 1, "512x512"},
      {"--undistort " + kData + "/calib/pinhole5_512.yml:left " + in + " " + out, 1, "no stereo entries"},
      {"--undistort " + kData + "/calib/ros_equidistant_512.yaml --model pinhole " + in + " " + out, 1, "contradicts"},
      {"--model fisheye " + in + " " + out, 2, "--undistort"},
      {"--calib " + kData + "/calib/pinhole5_512.yml:right " + in + " " + out, 1, "no stereo entries"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.args);
    const Run r = rt_warp(c.args);
    CHECK(r.status == c.status);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK(r.err.find("rt-warp") != std::string::npos);
  }
  CHECK(platform::read_image(in).u8.samples() == test_u8(8, 8, 1).samples());  // never touched
  // Non-finite coordinates in a --remap map.
  Image<float> bad(2, 2, 3);
  bad.view().at(1, 1, 0) = NAN;
  platform::write_image(kDir + "/nan.pfm", bad.view());
  const Run nan_map = rt_warp("--remap " + kDir + "/nan.pfm " + in + " " + out);
  CHECK(nan_map.status == 1);
  CHECK(nan_map.err.find("output pixel (1, 1) is not finite") != std::string::npos);
  platform::write_image(kDir + "/zero.pfm", Image<float>(2, 2, 3).view());
  const Run combo = rt_warp("--remap " + kDir + "/zero.pfm --rotate 3 " + in + " " + out);
  CHECK(combo.status == 2);
  CHECK(combo.err.find("cannot be combined") != std::string::npos);
  // A truncated input image.
  const std::string png = kDir + "/cut.png";
  platform::write_image(kDir + "/whole.png", test_u8(64, 64, 3).view());
  const std::string bytes = slurp(kDir + "/whole.png");
  write_raw(png, bytes.substr(0, bytes.size() - 40));
  const Run r = rt_warp(png + " " + out);
  CHECK(r.status == 1);
  CHECK(r.err.find("bad PNG") != std::string::npos);
  CHECK(access(out.c_str(), F_OK) != 0);  // nothing written
}

TEST_CASE("image files: JPEG round trip, corrupt JPEG refused, PNG compression levels") {
  Dir d;
  // JPEG is lossy: quality 95 keeps a smooth photo within a few levels.
  for (int c : {1, 3}) {
    CAPTURE(c);
    const auto img = photo_u8(96, 64, c);
    platform::WriteOptions o;
    o.jpeg_quality = 95;
    o.jpeg_subsampling = platform::JpegSubsampling::k444;
    platform::write_image(kDir + "/p.jpg", img.view(), o);
    const auto back = platform::read_image(kDir + "/p.jpg");
    REQUIRE(back.format == platform::SampleFormat::kU8);
    REQUIRE(back.channels() == c);
    REQUIRE(back.width() == 96);
    REQUIRE(back.height() == 64);
    double sum = 0;
    for (std::size_t i = 0; i < img.samples().size(); ++i) sum += std::fabs(double(back.u8.samples()[i]) - img.samples()[i]);
    CHECK(sum / double(img.samples().size()) < 3.0);  // measured 1.5 (gray), 2.6 (RGB: +-12-level texture)
    int w = 0, h = 0;
    CHECK(platform::read_image_size(kDir + "/p.jpg", &w, &h));
    CHECK((w == 96 && h == 64));
  }
  // Lower quality: a smaller file. 4:2:0 (default) is smaller than 4:4:4.
  const auto img = photo_u8(96, 64, 3);
  platform::WriteOptions q50;
  q50.jpeg_quality = 50;
  platform::write_image(kDir + "/q95.jpg", img.view());
  platform::write_image(kDir + "/q50.jpg", img.view(), q50);
  platform::WriteOptions s444;
  s444.jpeg_subsampling = platform::JpegSubsampling::k444;
  platform::write_image(kDir + "/s444.jpg", img.view(), s444);
  CHECK(slurp(kDir + "/q50.jpg").size() < slurp(kDir + "/q95.jpg").size());
  CHECK(slurp(kDir + "/q95.jpg").size() < slurp(kDir + "/s444.jpg").size());
  // A truncated or corrupt JPEG is refused with the reason, never decoded into partly gray pixels.
  const std::string jpg = slurp(kDir + "/q95.jpg");
  write_raw(kDir + "/cut.jpg", jpg.substr(0, jpg.size() / 2));
  std::string bad = jpg;
  for (std::size_t i = 200; i < 260 && i < bad.size(); ++i) bad[i] = char(0xFF);
  write_raw(kDir + "/bad.jpg", bad);
  for (const char* name : {"/cut.jpg", "/bad.jpg"}) {
    CAPTURE(name);
    std::string why;
    try {
      platform::read_image(kDir + name);
    } catch (const std::runtime_error& e) {
      why = e.what();
    }
    CHECK(why.find("bad JPEG") != std::string::npos);
  }
  write_raw(kDir + "/head.jpg", jpg.substr(0, 3));
  CHECK_THROWS_AS(platform::read_image(kDir + "/head.jpg"), std::runtime_error);
  // PNG: level 0 stores, level 9 compresses hardest; every level (and the fast default) decodes to
  // the same pixels.
  const auto p8 = photo_u8(120, 80, 3);
  platform::WriteOptions l0, l9;
  l0.png_level = 0;
  l9.png_level = 9;
  platform::write_image(kDir + "/l0.png", p8.view(), l0);
  platform::write_image(kDir + "/l9.png", p8.view(), l9);
  platform::write_image(kDir + "/ld.png", p8.view());
  CHECK(slurp(kDir + "/l0.png").size() > slurp(kDir + "/l9.png").size());
  CHECK(slurp(kDir + "/l0.png").size() >= p8.samples().size());
  for (const char* name : {"/l0.png", "/l9.png", "/ld.png"}) CHECK(platform::read_image(kDir + name).u8.samples() == p8.samples());
  platform::WriteOptions l10;
  l10.png_level = 10;
  CHECK_THROWS_AS(platform::write_image(kDir + "/l10.png", p8.view(), l10), std::invalid_argument);
  int w = 0, h = 0;
  CHECK(platform::read_image_size(kDir + "/l9.png", &w, &h));
  CHECK((w == 120 && h == 80));
  CHECK_FALSE(platform::read_image_size(kDir + "/head.jpg", &w, &h));
}

TEST_CASE("rt-warp: the engine (default) against the reference path at the engine's positions") {
  Dir d;
  const KernelDef* k = find_kernel("sacht-cubic");
  REQUIRE(k);
  const BorderSpec half;  // half-symmetric
  // RGB rotation about ((W-1)/2, (H-1)/2), gray undistortion with a constant border, and a remap.
  const auto rgb = photo_u8(97, 64, 3);
  platform::write_image(kDir + "/rgb.ppm", rgb.view());
  Image<uint8_t> gray512 = photo_u8(512, 512, 1);
  platform::write_image(kDir + "/gray.pgm", gray512.view());
  struct Case {
    std::string args, in, out;
    CoordMap map;
    BorderSpec border;
    const Image<uint8_t>* image;
  };
  std::vector<Case> cases;
  cases.push_back({"--rotate 7.5 --border half-symmetric", kDir + "/rgb.ppm", kDir + "/rot.ppm",
                   sample_map(97, 64, projective_map(rotation(7.5, 48, 31.5), 97, 64)), half, &rgb});
  BorderSpec constant;
  constant.mode = Border::kConstant;
  constant.fill = 0;
  CameraModel cam;
  cam.K = {400, 0, 255.5, 0, 400, 255.5, 0, 0, 1};
  cam.distortion = {-0.3, 0.1, 0.001, -0.0005, 0};
  {
    std::ofstream cal(kDir + "/cal.yml");
    cal << "%YAML:1.0\n---\nimage_width: 512\nimage_height: 512\n"
           "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 400., 0., 255.5, 0., 400., 255.5, 0., 0., 1. ]\n"
           "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ -0.3, 0.1, 0.001, -0.0005, 0. ]\n";
  }
  cases.push_back({"--undistort " + kDir + "/cal.yml --border constant", kDir + "/gray.pgm", kDir + "/und.pgm",
                   sample_map(512, 512, undistort_rectify_map(cam)), constant, &gray512});
  // A remap: a smooth swirl of a 60x40 output over the RGB image (3-channel PFM map: x, y, 0).
  Image<float> swirl(60, 40, 3);
  CoordMap swirl_map;
  swirl_map.width = 60;
  swirl_map.height = 40;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 60; ++x) {
      const double mx = 10 + 1.3 * x + 3 * std::sin(0.2 * y), my = 5 + 1.2 * y + 2.5 * std::cos(0.15 * x);
      swirl.view().at(x, y, 0) = float(mx);
      swirl.view().at(x, y, 1) = float(my);
      swirl_map.x.push_back(double(float(mx)));
      swirl_map.y.push_back(double(float(my)));
    }
  platform::write_image(kDir + "/swirl.pfm", swirl.view());
  cases.push_back({"--remap " + kDir + "/swirl.pfm --border half-symmetric", kDir + "/rgb.ppm", kDir + "/remap.ppm",
                   swirl_map, half, &rgb});
  for (const Case& c : cases) {
    CAPTURE(c.args);
    const Run e = rt_warp("--kernel sacht-cubic " + c.args + " " + c.in + " " + c.out);
    REQUIRE(e.status == 0);
    CHECK(e.err.find("engine (float32") != std::string::npos);
    const auto got = platform::read_image(c.out);
    const Image<uint8_t> want = reference_at_engine_positions(*c.image, c.map, *k, c.border);
    REQUIRE(got.u8.samples().size() == want.samples().size());
    // At the engine's positions only the float arithmetic differs: within one level.
    CHECK(max_abs_diff(got.u8.samples(), want.samples()) <= 1);
    // Against --reference at the exact positions: the 1/256-px rounding adds at most |gradient| /
    // 512 per axis (this image's steepest edges: ~1 level), so rarely more than a level.
    const std::string ref_path = kDir + "/ref" + c.out.substr(c.out.rfind('.'));
    REQUIRE(rt_warp("--quiet --reference --kernel sacht-cubic " + c.args + " " + c.in + " " + ref_path).status == 0);
    const auto ref = platform::read_image(ref_path);
    std::size_t off = 0;
    for (std::size_t i = 0; i < ref.u8.samples().size(); ++i) off += ref.u8.samples()[i] != got.u8.samples()[i];
    MESSAGE(c.args << ": engine vs --reference (exact positions): max " << max_abs_diff(got.u8.samples(), ref.u8.samples())
                    << " levels, " << 100.0 * double(off) / double(ref.u8.samples().size()) << " % of samples differ");
    CHECK(max_abs_diff(got.u8.samples(), ref.u8.samples()) <= 2);  // measured: 1
    CHECK(double(off) / double(ref.u8.samples().size()) < 0.05);    // measured: 1.7-2.1 %
  }
}

TEST_CASE("rt-warp: engine float output, --repeat, --threads, antialiasing on the reference path") {
  Dir d;
  const auto rgb = photo_u8(64, 48, 3);
  platform::write_image(kDir + "/rgb.png", rgb.view());
  // PFM output is the unclipped float result: a hard-edged image overshoots below 0 and above 255
  // with a quasi-interpolator, on the engine as on the reference path, and the two agree.
  Image<uint8_t> edges(40, 40, 1);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) edges.view().at(x, y) = ((x / 5 + y / 5) % 2) ? 255 : 0;
  platform::write_image(kDir + "/edges.pgm", edges.view());
  const Run pe = rt_warp("--kernel sacht-cubic --rotate 10 --repeat 3 " + kDir + "/edges.pgm " + kDir + "/e.pfm");
  REQUIRE(pe.status == 0);
  CHECK(pe.err.find("engine") != std::string::npos);
  CHECK(pe.err.find("step 3/3") != std::string::npos);  // a line per repeat
  REQUIRE(rt_warp("--quiet --reference --kernel sacht-cubic --rotate 10 --repeat 3 " + kDir + "/edges.pgm " + kDir + "/r.pfm").status == 0);
  const auto ef = platform::read_image(kDir + "/e.pfm"), rf = platform::read_image(kDir + "/r.pfm");
  REQUIRE(ef.format == platform::SampleFormat::kF32);
  float lo = 1e9f, hi = -1e9f;
  for (float v : ef.f32.samples()) lo = std::fmin(lo, v), hi = std::fmax(hi, v);
  CHECK(lo < -1.0f);
  CHECK(hi > 256.0f);
  // Three compounded rotations, positions rounded to 1/256 px each time, float in between: the
  // two paths agree to a small fraction of the 255 range (mean), a few levels at worst on edges.
  double sum = 0;
  for (std::size_t i = 0; i < ef.f32.samples().size(); ++i) sum += std::fabs(double(ef.f32.samples()[i]) - rf.f32.samples()[i]);
  CHECK(sum / double(ef.f32.samples().size()) < 0.5);
  CHECK(max_abs_diff(ef.f32.samples(), rf.f32.samples()) < 8.0);
  // The same result for every thread count, bit for bit (8-bit, PFM, repeats, undistortion).
  for (const std::string& args : {std::string("--rotate 13 --repeat 2"), std::string("--kernel sacht-quadratic --homography 1.1,0.05,-3,0.02,0.95,2,0.0005,0.0002,1"),
                                  std::string("--resize 150x100")}) {
    CAPTURE(args);
    for (const char* ext : {".png", ".pfm"}) {
      REQUIRE(rt_warp("--quiet --threads 1 " + args + " " + kDir + "/rgb.png " + kDir + "/t1" + ext).status == 0);
      REQUIRE(rt_warp("--quiet --threads 2 " + args + " " + kDir + "/rgb.png " + kDir + "/t2" + ext).status == 0);
      REQUIRE(rt_warp("--quiet --threads 5 " + args + " " + kDir + "/rgb.png " + kDir + "/t5" + ext).status == 0);
      CHECK(slurp(kDir + "/t1" + ext) == slurp(kDir + "/t2" + ext));
      CHECK(slurp(kDir + "/t1" + ext) == slurp(kDir + "/t5" + ext));
    }
  }
  // 16-bit in, 16-bit out on the engine, against the reference within a level of 65535 per 1/256 px.
  Image<uint16_t> deep(50, 30, 1);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 50; ++x) deep.view().at(x, y) = uint16_t(30000 + 20000 * std::sin(0.2 * x) * std::cos(0.15 * y));
  platform::write_image(kDir + "/deep.png", deep.view());
  REQUIRE(rt_warp("--quiet --rotate 5 " + kDir + "/deep.png " + kDir + "/de.png").status == 0);
  REQUIRE(rt_warp("--quiet --reference --rotate 5 " + kDir + "/deep.png " + kDir + "/dr.png").status == 0);
  const auto de = platform::read_image(kDir + "/de.png"), dr = platform::read_image(kDir + "/dr.png");
  REQUIRE(de.format == platform::SampleFormat::kU16);
  CHECK(max_abs_diff(de.u16.samples(), dr.u16.samples()) < 40);  // gradient <= 4000 / px: <= 16 per 1/256 px and axis
  // Antialiased downscaling is not a point map: it runs on the reference path, and says so.
  const Run down = rt_warp("--resize 20x15 " + kDir + "/rgb.png " + kDir + "/small.png");
  REQUIRE(down.status == 0);
  CHECK(down.err.find("reference path") != std::string::npos);
  REQUIRE(rt_warp("--quiet --reference --resize 20x15 " + kDir + "/rgb.png " + kDir + "/small_ref.png").status == 0);
  CHECK(slurp(kDir + "/small.png") == slurp(kDir + "/small_ref.png"));
  const Run up = rt_warp("--resize 100x75 " + kDir + "/rgb.png " + kDir + "/big.png");
  REQUIRE(up.status == 0);
  CHECK(up.err.find("engine") != std::string::npos);
  // JPEG in and out through rt-warp; --jpeg-quality and --png-level reach the encoder.
  REQUIRE(rt_warp("--quiet --rotate 3 --jpeg-quality 60 " + kDir + "/rgb.png " + kDir + "/o60.jpg").status == 0);
  REQUIRE(rt_warp("--quiet --rotate 3 --jpeg-quality 98 " + kDir + "/rgb.png " + kDir + "/o98.jpg").status == 0);
  CHECK(slurp(kDir + "/o60.jpg").size() < slurp(kDir + "/o98.jpg").size());
  REQUIRE(rt_warp("--quiet --translate 0,0 " + kDir + "/o98.jpg " + kDir + "/fromjpg.png").status == 0);
  CHECK(platform::read_image(kDir + "/fromjpg.png").channels() == 3);
  REQUIRE(rt_warp("--quiet --rotate 3 --png-level 0 " + kDir + "/rgb.png " + kDir + "/l0.png").status == 0);
  REQUIRE(rt_warp("--quiet --rotate 3 --png-level 9 " + kDir + "/rgb.png " + kDir + "/l9.png").status == 0);
  CHECK(slurp(kDir + "/l0.png").size() > slurp(kDir + "/l9.png").size());
  CHECK(platform::read_image(kDir + "/l0.png").u8.samples() == platform::read_image(kDir + "/l9.png").u8.samples());
}

TEST_CASE("rt-warp: bad engine, JPEG and PNG options give a clear message") {
  Dir d;
  const std::string in = kDir + "/in.png", out = kDir + "/out.png";
  platform::write_image(in, photo_u8(16, 16, 3).view());
  platform::write_image(kDir + "/ok.jpg", photo_u8(64, 64, 3).view());
  const std::string jpg = slurp(kDir + "/ok.jpg");
  write_raw(kDir + "/cut.jpg", jpg.substr(0, jpg.size() / 2));
  struct Case {
    std::string args;
    int status;
    const char* says;
  } cases[] = {
      {"--threads 0 " + in + " " + out, 2, "--threads"},
      {"--threads 1.5 " + in + " " + out, 2, "--threads"},
      {"--png-level 10 " + in + " " + out, 2, "--png-level"},
      {"--jpeg-quality 0 " + in + " " + kDir + "/o.jpg", 2, "--jpeg-quality"},
      {"--jpeg-subsampling 411 " + in + " " + kDir + "/o.jpg", 2, "--jpeg-subsampling"},
      {"--depth 16 " + in + " " + kDir + "/o.jpg", 2, "JPEG holds 8-bit"},
      {kDir + "/cut.jpg " + out, 1, "bad JPEG"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.args);
    const Run r = rt_warp(c.args);
    CHECK(r.status == c.status);
    CHECK(r.err.find(c.says) != std::string::npos);
  }
  CHECK(access(out.c_str(), F_OK) != 0);
  // 4 channels cannot be a JPEG: refused with the reason, nothing written.
  platform::write_image(kDir + "/rgba.png", photo_u8(16, 16, 4).view());
  const Run r4 = rt_warp("--rotate 2 " + kDir + "/rgba.png " + kDir + "/o4.jpg");
  CHECK(r4.status == 1);
  CHECK(r4.err.find("JPEG holds 1 (gray) or 3 (RGB) channels") != std::string::npos);
  CHECK(access((kDir + "/o4.jpg").c_str(), F_OK) != 0);
}
