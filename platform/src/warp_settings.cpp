#include "platform/warp_settings.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "rt_resample/cli.h"
#include "rt_resample/kernels.h"

namespace platform {

namespace {
using Type = WarpSettingInfo::Type;

const WarpSettingInfo* find_row(const std::string& name) {
  for (const auto& row : warp_setting_table())
    if (name == row.name) return &row;
  return nullptr;
}

const WarpSettingInfo& row_or_throw(const std::string& name) {
  if (const auto* row = find_row(name)) return *row;
  std::string names;
  for (const auto& row : warp_setting_table()) names += std::string(names.empty() ? "" : ", ") + row.name;
  throw std::invalid_argument("unknown warp setting '" + name + "' (" + names + ")");
}

std::string shortest(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string bounds_text(const WarpSettingInfo& row) {
  return shortest(row.min) + ".." + shortest(row.max);
}

// The whole text as one finite number within the row's bounds (an integer for kInt), by the
// tools' strict number parsing (rt_resample/cli.h).
double parse_number(const WarpSettingInfo& row, const std::string& text) {
  if (row.type == Type::kInt)
    return double(rt_resample::cli::parse_integer(text, std::llround(row.min), std::llround(row.max)));
  return rt_resample::cli::parse_number(text, rt_resample::cli::Range::closed(row.min, row.max));
}

void check_bounds(const WarpSettingInfo& row, double v) {
  const char* what = row.type == Type::kInt ? "an integer" : "a number";
  if (!std::isfinite(v) || v < row.min || v > row.max || (row.type == Type::kInt && v != std::floor(v)))
    throw std::invalid_argument(std::string("wants ") + what + " in " + bounds_text(row) + ", got " + shortest(v));
}

const rt_resample::KernelDef& kernel_or_throw(const std::string& name) {
  if (const auto* k = rt_resample::find_kernel(name)) return *k;
  throw std::invalid_argument("unknown kernel '" + name + "' (have: " + rt_resample::kernel_names() + ")");
}

rt_resample::Border border_or_throw(const std::string& name) {
  rt_resample::Border b;
  if (!rt_resample::parse_border(name.c_str(), &b))
    throw std::invalid_argument("unknown border '" + name + "' (" + rt_resample::border_names_help() + ")");
  return b;
}

std::optional<rt_resample::LensModel> model_or_throw(const std::string& name) {
  if (name.empty()) return std::nullopt;
  if (name == "pinhole") return rt_resample::LensModel::kPinhole;
  if (name == "fisheye") return rt_resample::LensModel::kFisheye;
  throw std::invalid_argument("unknown model '" + name + "' (pinhole, fisheye; empty: the file decides)");
}

rt_resample::engine::Arithmetic arithmetic_or_throw(const std::string& name) {
  using rt_resample::engine::Arithmetic;
  if (name == "auto") return Arithmetic::kAuto;
  if (name == "float") return Arithmetic::kFloat;
  if (name == "fixed") return Arithmetic::kFixed;
  throw std::invalid_argument("unknown arithmetic '" + name + "' (auto, float, fixed)");
}

// Checks a string setting's value (numbers are checked by their bounds).
void check_string(const std::string& name, const std::string& value) {
  if (name == "warp") (void)WarpSpec::parse(value);
  else if (name == "kernel") (void)kernel_or_throw(value);
  else if (name == "border") (void)border_or_throw(value);
  else if (name == "model") (void)model_or_throw(value);
  else if (name == "arithmetic") (void)arithmetic_or_throw(value);
  // calib: a path, read when the map is built (it may not exist yet when a pipeline is described).
}
}  // namespace

const std::vector<WarpSettingInfo>& warp_setting_table() {
  static const std::vector<WarpSettingInfo> table = {
      {"calib", Type::kString, "FILE[:left|right]",
       "calibration: OpenCV FileStorage (YAML, JSON, XML), ROS camera_info YAML or .ini/ost.txt; "
       "FILE:left|right for a stereo file, INTRINSICS,EXTRINSICS[:left|right] for OpenCV's split stereo "
       "files (empty: the bundled 1280x720 calibration)", 0, 0},
      {"warp", Type::kString, "W",
       "undistort | rotate:DEG | translate:DX,DY | affine:A,B,C,D,E,F | homography:H1,..,H9 | resize:WxH", 0, 0},
      {"kernel", Type::kString, "NAME", "quasi-interpolator by name (rt-warp --list-kernels)", 0, 0},
      {"border", Type::kString, "B",
       "constant | half-symmetric | whole-symmetric | clamp (OpenCV's names: reflect = half-symmetric, "
       "reflect101 = whole-symmetric, replicate = clamp)", 0, 0},
      {"fill", Type::kDouble, "V", "output value outside the image with border constant (sample units)", -1e9, 1e9},
      {"model", Type::kString, "M",
       "pinhole | fisheye: the lens model when the calibration does not say (it decides 4 coefficients)", 0, 0},
      {"alpha", Type::kDouble, "A",
       "new camera matrix: -1 the file's P, else K; 0 (only valid pixels) .. 1 (every source pixel) as "
       "OpenCV's getOptimalNewCameraMatrix (fisheye: balance)", -1, 1},
      {"threads", Type::kInt, "N", "engine worker threads", 1, 256},
      {"arithmetic", Type::kString, "A",
       "auto | float | fixed: the engine's arithmetic (fixed point for 8-bit formats only)", 0, 0},
  };
  return table;
}

std::string warp_setting_default(const char* name) { return get_warp_setting(WarpSettings{}, name); }

double get_warp_number(const WarpSettings& s, const std::string& name) {
  if (row_or_throw(name).type == Type::kString) throw std::invalid_argument(name + ": is text, not a number");
  if (name == "fill") return s.fill;
  if (name == "alpha") return s.alpha;
  return s.threads;
}

std::string get_warp_setting(const WarpSettings& s, const std::string& name) {
  const WarpSettingInfo& row = row_or_throw(name);
  if (row.type == Type::kInt) return std::to_string(int(get_warp_number(s, name)));
  if (row.type == Type::kDouble) return shortest(get_warp_number(s, name));
  if (name == "calib") return s.calib;
  if (name == "warp") return s.warp;
  if (name == "kernel") return s.kernel;
  if (name == "border") return s.border;
  if (name == "model") return s.model;
  return s.arithmetic;
}

// Runs `f`, prefixing the message of an std::invalid_argument it throws with "NAME: ".
template <typename F>
void named(const std::string& name, F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(name + ": " + e.what());
  }
}

void set_warp_setting(WarpSettings& s, const std::string& name, const std::string& value) {
  const WarpSettingInfo& row = row_or_throw(name);
  if (row.type != Type::kString) {
    double v = 0;
    named(name, [&] { v = parse_number(row, value); });
    set_warp_setting(s, name, v);
    return;
  }
  named(name, [&] { check_string(name, value); });
  if (name == "calib") s.calib = value;
  else if (name == "warp") s.warp = value;
  else if (name == "kernel") s.kernel = value;
  else if (name == "border") s.border = value;
  else if (name == "model") s.model = value;
  else s.arithmetic = value;
}

void set_warp_setting(WarpSettings& s, const std::string& name, double value) {
  const WarpSettingInfo& row = row_or_throw(name);
  if (row.type == Type::kString) throw std::invalid_argument(name + ": takes text, not a number");
  named(name, [&] { check_bounds(row, value); });
  if (name == "fill") s.fill = value;
  else if (name == "alpha") s.alpha = value;
  else s.threads = int(value);
}

ResolvedWarp resolve(const WarpSettings& s) {
  ResolvedWarp r;
  named("fill", [&] { check_bounds(*find_row("fill"), s.fill); });
  named("alpha", [&] { check_bounds(*find_row("alpha"), s.alpha); });
  named("threads", [&] { check_bounds(*find_row("threads"), s.threads); });
  named("kernel", [&] { r.kernel = &kernel_or_throw(s.kernel); });
  named("warp", [&] { r.warp = WarpSpec::parse(s.warp); });
  named("border", [&] { r.border = {border_or_throw(s.border), s.fill}; });
  named("arithmetic", [&] { r.arithmetic = arithmetic_or_throw(s.arithmetic); });
  named("model", [&] { r.request.model = model_or_throw(s.model); });
  r.threads = s.threads;
  r.calibration = s.calib;
  r.alpha = s.alpha;
  if (r.alpha >= 0 && r.warp.kind != WarpSpec::Kind::kUndistort)
    throw std::invalid_argument("alpha: applies to the undistort warp only, not to '" + s.warp + "'");
  return r;
}

WarpProcessorOptions processor_options(const ResolvedWarp& r) {
  WarpProcessorOptions o;
  o.warp = r.warp;
  o.calibration = r.calibration;
  o.undistort.model = r.request.model;
  o.undistort.alpha = r.alpha;
  o.border = r.border;
  o.threads = r.threads;
  o.arithmetic = r.arithmetic;
  return o;
}

rt_resample::CoordMap build_warp_map(const ResolvedWarp& r, Size input, std::string* description) {
  const WarpProcessorOptions o = processor_options(r);
  return build_warp_map(o.warp, o.calibration, input, description, o.undistort);
}

}  // namespace platform
