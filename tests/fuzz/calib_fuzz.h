// The calibration harnesses (fuzz_calib_yaml, _json, _xml, _ros): rt_resample::parse_calibration
// (what read_calibration runs on a file's text) for a mono request and for each stereo side, each
// with another --model, then what the tools do next with a calibration: with_alpha (the new
// camera matrix) and a few distorted points. The input must look like the target's format to
// parse_calibration's detection (first character '<' XML, '{' JSON, a "[section]" line ROS INI,
// else YAML); the others' inputs are left to their own targets.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_support.h"
#include "rt_resample/calibration.h"

namespace qiwarp_fuzz {

enum class CalibSyntax { kYaml, kJson, kXml, kIni };

// parse_calibration's guess of the syntax, from the first character (the INI guess is checked by
// the reader itself: "[a, b]" is a YAML sequence).
inline CalibSyntax calib_syntax(const std::string& text) {
  const std::size_t bom = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  const std::size_t first = text.find_first_not_of(" \t\r\n", bom);
  if (first == std::string::npos) return CalibSyntax::kYaml;
  if (text[first] == '<') return CalibSyntax::kXml;
  if (text[first] == '{') return CalibSyntax::kJson;
  if (text[first] == '[') return CalibSyntax::kIni;
  return CalibSyntax::kYaml;
}

inline void fuzz_calibration(const uint8_t* data, size_t size, CalibSyntax syntax) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (calib_syntax(text) != syntax && !(syntax == CalibSyntax::kYaml && calib_syntax(text) == CalibSyntax::kIni))
    return;
  using rt_resample::LensModel;
  using rt_resample::StereoSide;
  const rt_resample::CalibrationRequest requests[] = {
      {StereoSide::kNone, std::nullopt}, {StereoSide::kLeft, LensModel::kPinhole}, {StereoSide::kRight, LensModel::kFisheye}};
  for (const auto& request : requests) {
    rt_resample::Calibration c;
    try {
      c = rt_resample::parse_calibration(text, "fuzz-input", request);
    } catch (const std::runtime_error&) {
      continue;  // bad data: the documented outcome
    }
    // A calibration the reader returns is usable (it says so).
    FUZZ_CHECK(rt_resample::validate_camera(c.camera).empty());
    FUZZ_CHECK(c.camera.width >= 0 && c.camera.height >= 0);
    for (double x : {-1.0, 0.0, 0.25, 2.0}) (void)rt_resample::distort_point(c.camera, x, -x / 2);
    if (c.camera.width > 0 && c.camera.height > 0) {
      for (double alpha : {0.0, 1.0}) {
        try {
          const rt_resample::CameraModel cam = rt_resample::with_alpha(c.camera, alpha);
          FUZZ_CHECK(rt_resample::validate_camera(cam).empty());
        } catch (const std::invalid_argument&) {
          // documented: a degenerate new camera matrix
        }
      }
    }
  }
}

}  // namespace qiwarp_fuzz
