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
