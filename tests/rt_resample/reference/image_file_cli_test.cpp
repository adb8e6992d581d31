// Image files (PNG 8/16, PGM/PPM, PFM) and the rt-warp command line: round trips, exact results of
// simple warps, and a clear error with a non-zero exit for every kind of bad input.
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
  const int rc = std::system((std::string(RT_WARP_EXE) + " " + args + " >/dev/null 2>" + err).c_str());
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
  CHECK_THROWS_AS(platform::write_image(kDir + "/x.jpg", test_u8(2, 2, 1).view()), std::runtime_error);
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
  REQUIRE(rt_warp("--quiet --kernel bspline3 --rotate 30 --rotate -30 " + in + " " + kDir + "/rr.pgm").status == 0);
  CHECK(platform::read_image(kDir + "/rr.pgm").u8.samples() == img.samples());  // one resampling, composed map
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
      {"--rotate abc " + in + " " + out, 2, "not a finite number"},
      {"--translate nan,1 " + in + " " + out, 2, "not a finite number"},
      {"--translate 1 " + in + " " + out, 2, "needs 2"},
      {"--resize 0x10 " + in + " " + out, 2, "positive"},
      {"--resize 99999999x99999999 " + in + " " + out, 2, "too large"},
      {"--resize 20000x20000 " + in + " " + out, 2, "too large"},
      {"--affine 1,2,0,2,4,0 " + in + " " + out, 1, "singular"},
      {"--homography 0,0,0,0,0,0,0,0,0 " + in + " " + out, 1, "singular"},
      {"--border mirror " + in + " " + out, 2, "--border"},
      {"--fill 3 " + in + " " + out, 2, "--border constant"},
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
