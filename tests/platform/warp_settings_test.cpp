// The one table of warp settings that rt-camera's options and the GStreamer element's properties
// are generated from: defaults, strict parsing, resolution into the engine's types, and the maps
// that alpha and the lens model choose.
#include <doctest/doctest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "platform/warp_settings.h"
#include "rt_resample/kernels.h"

using namespace platform;

namespace {
std::string error_of(WarpSettings& s, const std::string& name, const std::string& value) {
  try {
    set_warp_setting(s, name, value);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Output pixels on the map's border whose input position lies outside the input image by more
// than `margin` pixels.
int border_pixels_outside(const rt_resample::CoordMap& m, Size in, double margin) {
  int outside = 0;
  auto check = [&](int i, int j) {
    const double x = m.x[size_t(j) * size_t(m.width) + size_t(i)], y = m.y[size_t(j) * size_t(m.width) + size_t(i)];
    if (!(x >= -margin && x <= in.width - 1 + margin && y >= -margin && y <= in.height - 1 + margin)) ++outside;
  };
  for (int i = 0; i < m.width; ++i) check(i, 0), check(i, m.height - 1);
  for (int j = 0; j < m.height; ++j) check(0, j), check(m.width - 1, j);
  return outside;
}
}  // namespace

TEST_CASE("warp settings: every row has a default the table itself accepts, and names are unique") {
  std::set<std::string> names;
  WarpSettings s;
  for (const auto& row : warp_setting_table()) {
    CAPTURE(row.name);
    CHECK(names.insert(row.name).second);
    CHECK(std::string(row.help).size() > 10);
    const std::string def = warp_setting_default(row.name);
    CHECK(error_of(s, row.name, def) == "");
    CHECK(get_warp_setting(s, row.name) == def);
  }
  CHECK(names == std::set<std::string>{"calib", "warp", "kernel", "border", "fill", "model", "alpha", "threads",
                                       "arithmetic"});
  // The defaults rt-camera has always had: the optimized quadratic, black outside the image.
  CHECK(warp_setting_default("kernel") == "sacht-quadratic");
  CHECK(warp_setting_default("border") == "constant");
  CHECK(warp_setting_default("warp") == "undistort");
  CHECK(warp_setting_default("threads") == "1");
  CHECK(warp_setting_default("alpha") == "-1");
}

TEST_CASE("warp settings: numbers are parsed strictly, names are checked, messages name the setting") {
  WarpSettings s;
  for (const char* bad : {"1e-4abc", "", "nan", "inf", "0x", "2.7", "0", "257", "-1"})
    CHECK(error_of(s, "threads", bad).rfind("threads: wants an integer in 1..256", 0) == 0);
  CHECK(error_of(s, "threads", "4") == "");
  CHECK(s.threads == 4);
  CHECK(error_of(s, "alpha", "1.5").rfind("alpha: wants a number in -1..1", 0) == 0);
  CHECK(error_of(s, "alpha", "nan") != "");
  CHECK(error_of(s, "alpha", "0.25") == "");
  CHECK(s.alpha == 0.25);
  CHECK(error_of(s, "fill", "12.5") == "");
  CHECK(s.fill == 12.5);
  CHECK(error_of(s, "kernel", "bicubic").rfind("kernel: unknown kernel 'bicubic' (have: ", 0) == 0);
  CHECK(error_of(s, "border", "mirror").rfind("border: unknown border 'mirror'", 0) == 0);
  CHECK(error_of(s, "arithmetic", "int").rfind("arithmetic: unknown arithmetic 'int'", 0) == 0);
  CHECK(error_of(s, "model", "kannala").rfind("model: unknown model 'kannala'", 0) == 0);
  CHECK(error_of(s, "warp", "rotate:x").rfind("warp: ", 0) == 0);
  CHECK(error_of(s, "warp", "spin:3").rfind("warp: unknown --warp", 0) == 0);
  CHECK(error_of(s, "nope", "1").rfind("unknown warp setting 'nope'", 0) == 0);
  // A rejected value leaves the setting as it was.
  CHECK(s.kernel == "sacht-quadratic");
  CHECK_THROWS_AS(set_warp_setting(s, "kernel", 3.0), std::invalid_argument);
  CHECK_THROWS_AS(set_warp_setting(s, "threads", 2.5), std::invalid_argument);
  CHECK_NOTHROW(set_warp_setting(s, "threads", 2.0));
  CHECK(s.threads == 2);
}

TEST_CASE("warp settings: resolve gives the engine's types and refuses what was set around the checks") {
  WarpSettings s;
  set_warp_setting(s, "kernel", "sacht-cubic");
  set_warp_setting(s, "border", "clamp");
  set_warp_setting(s, "arithmetic", "fixed");
  set_warp_setting(s, "warp", "rotate:7");
  set_warp_setting(s, "model", "fisheye");
  const ResolvedWarp r = resolve(s);
  CHECK(r.kernel == rt_resample::find_kernel("sacht-cubic"));
  CHECK(r.border.mode == rt_resample::Border::kClamp);
  CHECK(r.arithmetic == rt_resample::engine::Arithmetic::kFixed);
  CHECK(r.warp.kind == WarpSpec::Kind::kProjective);
  CHECK(r.request.model == rt_resample::LensModel::kFisheye);
  const WarpProcessorOptions o = processor_options(r);
  CHECK(o.arithmetic == rt_resample::engine::Arithmetic::kFixed);
  CHECK(o.undistort.model == rt_resample::LensModel::kFisheye);

  WarpSettings direct;  // fields written without set_warp_setting are checked by resolve
  direct.kernel = "lanczos";
  CHECK_THROWS_WITH_AS(resolve(direct), doctest::Contains("kernel: unknown kernel 'lanczos'"), std::invalid_argument);
  direct = {};
  direct.threads = 0;
  CHECK_THROWS_WITH_AS(resolve(direct), doctest::Contains("threads: "), std::invalid_argument);
  direct = {};
  direct.alpha = 0.5;
  direct.warp = "rotate:3";
  CHECK_THROWS_WITH_AS(resolve(direct), doctest::Contains("alpha: applies to the undistort warp only"),
                       std::invalid_argument);
}

TEST_CASE("warp settings: alpha chooses the new camera matrix of the undistortion") {
  // The bundled 1280x720 calibration has barrel distortion: with the file's K every output pixel
  // sees the source (the corners are pulled inwards) but the source's edges are cropped away.
  // alpha 0 keeps only valid pixels and as many as can be (OpenCV's 9x9 grid reaches x = W, so up to
  // about a pixel past the last column may be sampled: margin 1.25); alpha 1 keeps every source
  // pixel, so parts of the output border see no source at all.
  const Size in{1280, 720};
  WarpSettings s;
  std::string d_k, d0, d1;
  const auto m_k = build_warp_map(resolve(s), in, &d_k);
  set_warp_setting(s, "alpha", "0");
  const auto m0 = build_warp_map(resolve(s), in, &d0);
  set_warp_setting(s, "alpha", "1");
  const auto m1 = build_warp_map(resolve(s), in, &d1);
  CHECK(d_k.find("alpha") == std::string::npos);
  CHECK(d0.find("alpha 0") != std::string::npos);
  CHECK(d1.find("alpha 1") != std::string::npos);
  CHECK(border_pixels_outside(m_k, in, 0.5) == 0);
  CHECK(border_pixels_outside(m0, in, 1.25) == 0);
  CHECK(border_pixels_outside(m1, in, 0.5) > 100);
  // The input columns the map reaches: alpha 1 all of them; alpha 0 too (its valid rectangle
  // touches the source's edges at mid-height); K, whose focal length stays, crops them.
  auto column_span = [&](const rt_resample::CoordMap& m) {
    double lo = 1e9, hi = -1e9;
    for (size_t i = 0; i < m.x.size(); ++i)
      if (m.x[i] > -1 && m.x[i] < in.width && m.y[i] > -1 && m.y[i] < in.height)
        lo = std::min(lo, m.x[i]), hi = std::max(hi, m.x[i]);
    return hi - lo;
  };
  CHECK(column_span(m1) > in.width - 3.0);
  CHECK(column_span(m_k) < column_span(m1) - 10.0);
  CHECK(column_span(m0) > in.width - 3.0);
  MESSAGE("input columns reached: alpha 1 " << column_span(m1) << ", K " << column_span(m_k) << ", alpha 0 "
                                            << column_span(m0));
}
