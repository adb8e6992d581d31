// The shared grammar's names as platform sees them: the warp settings (rt-camera's options, the
// GStreamer element's properties) take OpenCV's border names and parse numbers with
// rt_resample/cli.h; the capture formats take gray8 as well as grey.
#include <doctest/doctest.h>

#include <stdexcept>
#include <string>

#include "platform/pixel_format.h"
#include "platform/warp_settings.h"

namespace {
std::string error_of(platform::WarpSettings& s, const std::string& name, const std::string& value) {
  try {
    platform::set_warp_setting(s, name, value);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("warp settings: OpenCV's border names are aliases, constant is the default") {
  using rt_resample::Border;
  platform::WarpSettings s;
  CHECK(s.border == "constant");
  CHECK(platform::resolve(s).border.mode == Border::kConstant);
  CHECK(platform::resolve(s).border.fill == 0.0);
  const struct {
    const char* name;
    Border mode;
  } names[] = {{"reflect", Border::kHalfSymmetric}, {"reflect101", Border::kWholeSymmetric},
               {"replicate", Border::kClamp}, {"half-symmetric", Border::kHalfSymmetric}};
  for (const auto& n : names) {
    CAPTURE(n.name);
    REQUIRE(error_of(s, "border", n.name) == "");
    CHECK(platform::resolve(s).border.mode == n.mode);
  }
  const std::string e = error_of(s, "border", "wrap");
  CHECK(e.rfind("border: unknown border 'wrap' (constant, half-symmetric (= reflect)", 0) == 0);
}

TEST_CASE("warp settings: numbers by the tools' strict parser") {
  platform::WarpSettings s;
  CHECK(error_of(s, "threads", "2.7") == "threads: wants an integer in 1..256, got '2.7'");
  CHECK(error_of(s, "threads", "2.0") != "");  // an integer is digits, not a whole number
  CHECK(error_of(s, "fill", "1e-4abc").rfind("fill: wants a number in ", 0) == 0);
  CHECK(error_of(s, "alpha", "nan") == "alpha: wants a number in -1..1, got 'nan'");
  CHECK(error_of(s, "kernel", "bicubic").rfind("kernel: unknown kernel 'bicubic' (have: ", 0) == 0);
}

TEST_CASE("capture formats: gray8 and grey both") {
  for (const char* n : {"grey", "gray", "gray8", "GREY8"}) {
    CAPTURE(n);
    CHECK(platform::parse_pixel_format(n) == platform::PixelFormat::kGREY);
  }
  CHECK(std::string(platform::pixel_format_name(platform::PixelFormat::kGREY)) == "grey");
}

#ifdef RT_WARP_EXE
#include <unistd.h>

#include <cstdlib>

#include "platform/image_file.h"

// rt-warp's border default is the live path's: constant with fill 0 (OpenCV's BORDER_CONSTANT);
// --border half-symmetric (or OpenCV's name for it, reflect) gives the thesis's extension.
TEST_CASE("rt-warp: border constant by default, reflect = half-symmetric") {
  const std::string dir = "/tmp/qiwarp_cli_border_" + std::to_string(::getpid());
  REQUIRE(std::system(("mkdir -p " + dir).c_str()) == 0);
  rt_resample::Image<uint8_t> img(16, 8, 1);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) img.view().at(x, y) = uint8_t(100 + 7 * x + y);
  platform::write_image(dir + "/in.pgm", img.view());
  auto warp = [&](const std::string& args, const std::string& out) {
    const std::string cmd = std::string(RT_WARP_EXE) + " --quiet --overwrite --kernel bspline3 --translate 3,0 " + args + " " +
                            dir + "/in.pgm " + dir + "/" + out;
    REQUIRE(std::system(cmd.c_str()) == 0);
    return platform::read_image(dir + "/" + out);
  };
  const auto def = warp("", "def.pgm"), half = warp("--border half-symmetric", "half.pgm"),
             refl = warp("--border=reflect", "refl.pgm");
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 3; ++x) {
      CHECK(def.u8.view().at(x, y) == 0);                                   // outside: fill 0
      CHECK(half.u8.view().at(x, y) == img.view().at(2 - x, y));            // mirrored about the edge
      CHECK(refl.u8.view().at(x, y) == half.u8.view().at(x, y));
    }
    for (int x = 3; x < 16; ++x) CHECK(def.u8.view().at(x, y) == img.view().at(x - 3, y));
  }
  (void)std::system(("rm -rf " + dir).c_str());
}
#endif
