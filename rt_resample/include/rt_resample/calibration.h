// Camera calibration files, read without OpenCV:
// - OpenCV FileStorage YAML (%YAML:1.0, !!opencv-matrix with rows/cols/dt/data) and its JSON form
//   ("type_id": "opencv-matrix"): camera_matrix, distortion_coefficients, optional R, P,
//   image_width, image_height, distortion_model; stereo files with M1 D1 [R1 P1] / M2 D2 [R2 P2];
// - ROS camera_info YAML: camera_matrix, distortion_model (plumb_bob | rational_polynomial |
//   equidistant), distortion_coefficients, rectification_matrix, projection_matrix.
// The file kind is detected from the content (JSON when it starts with '{').
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rt_resample/camera_model.h"

namespace rt_resample {

enum class StereoSide { kNone, kLeft, kRight };

struct CalibrationRequest {
  StereoSide side = StereoSide::kNone;   // which camera of a stereo file
  std::optional<LensModel> model;        // --model: decides a 4-coefficient vector
};

struct Calibration {
  CameraModel camera;
  std::vector<std::string> notes;  // e.g. the pinhole assumption for 4 coefficients
};

// Splits "FILE[:left|right]" into the path and the side.
void split_calibration_argument(const std::string& arg, std::string* path, StereoSide* side);

// Parses calibration text; `origin` names it in messages. Throws std::runtime_error with the origin
// and the reason for malformed, incomplete, ambiguous or singular calibrations.
Calibration parse_calibration(const std::string& text, const std::string& origin,
                              const CalibrationRequest& request);

// Reads and parses a file.
Calibration read_calibration(const std::string& path, const CalibrationRequest& request);

}  // namespace rt_resample
