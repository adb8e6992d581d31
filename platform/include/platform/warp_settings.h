// The warp settings every live front end takes, and the one table that names, documents and parses
// them: rt-camera's options (--calib, --warp, --kernel, ...) and the GStreamer element's properties
// (calib, warp, kernel, ...) are generated from warp_setting_table(), so the two can never disagree
// on a name, a default or what a value means.
//
//   platform::WarpSettings s;                         // the defaults of the table
//   platform::set_warp_setting(s, "kernel", "sacht-cubic");   // throws std::invalid_argument
//   platform::ResolvedWarp r = platform::resolve(s);  // kernel, border, arithmetic, warp checked
//   CoordMap map = platform::build_warp_map(r, input_size, &description);
#pragma once

#include <string>
#include <vector>

#include "platform/pixel_format.h"
#include "platform/warp_processor.h"
#include "rt_resample/border.h"
#include "rt_resample/calibration.h"
#include "rt_resample/coord_map.h"
#include "rt_resample/engine/resampler.h"
#include "rt_resample/kernel_def.h"

namespace platform {

// Settings as text and numbers, exactly as a user gives them (a command line, a gst-launch line).
struct WarpSettings {
  std::string calib;                 // path[:left|right]; empty: the bundled calibration
  std::string warp = "undistort";    // WarpSpec syntax
  std::string kernel = "sacht-quadratic";
  std::string border = "constant";   // live output: black outside the image, not mirrored content
  double fill = 0.0;                 // with border constant, in output sample units
  std::string model;                 // "" (the file decides) | pinhole | fisheye
  double alpha = -1.0;               // < 0: unset (the file's P, else K); 0..1: see camera_model.h
  int threads = 1;
  std::string arithmetic = "auto";   // auto | float | fixed
};

// One row per setting. `name` is the property name; the command-line option is "--" + name.
struct WarpSettingInfo {
  enum class Type { kString, kDouble, kInt };
  const char* name;
  Type type;
  const char* value_name;   // for help texts, e.g. "FILE[:left|right]"
  const char* help;         // one line
  double min, max;          // kDouble / kInt bounds (inclusive)
};
const std::vector<WarpSettingInfo>& warp_setting_table();

// The default value of `name` as text (what --help shows in brackets).
std::string warp_setting_default(const char* name);
// The current value of `name` in `s` as text (numbers to 6 significant digits, as --help shows them).
std::string get_warp_setting(const WarpSettings& s, const std::string& name);
// The exact value of a kDouble / kInt setting (std::invalid_argument for a text setting).
double get_warp_number(const WarpSettings& s, const std::string& name);
// Parses `value` strictly (numbers: the whole text, finite, within bounds; names: known ones) into
// `s`. Throws std::invalid_argument naming the setting and the accepted values.
void set_warp_setting(WarpSettings& s, const std::string& name, const std::string& value);
// Typed setters for the element's numeric properties (same checks).
void set_warp_setting(WarpSettings& s, const std::string& name, double value);

// rt-camera's help lists the table through rt_resample/cli.h's Parser (a row per setting, the
// default in brackets), the same generator as every tool's help.

// The settings checked and turned into the engine's types.
struct ResolvedWarp {
  const rt_resample::KernelDef* kernel = nullptr;
  WarpSpec warp;
  rt_resample::BorderSpec border;
  rt_resample::engine::Arithmetic arithmetic = rt_resample::engine::Arithmetic::kAuto;
  int threads = 1;
  std::string calibration;           // as WarpSettings::calib
  rt_resample::CalibrationRequest request;  // side is filled from calibration by build_warp_map
  double alpha = -1.0;
};
// Throws std::invalid_argument with the setting's name and what is accepted.
ResolvedWarp resolve(const WarpSettings& s);

// The same as the live processors' options (make_warp_processor).
WarpProcessorOptions processor_options(const ResolvedWarp& r);

// The map for input frames of `input` size (see build_warp_map in warp_processor.h), honouring the
// lens model and alpha of `r`.
rt_resample::CoordMap build_warp_map(const ResolvedWarp& r, Size input, std::string* description);

}  // namespace platform
