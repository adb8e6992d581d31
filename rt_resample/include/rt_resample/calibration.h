// Camera calibration files, read without OpenCV:
// - OpenCV FileStorage YAML (%YAML:1.0, !!opencv-matrix with rows/cols/dt/data), JSON
//   ("type_id": "opencv-matrix", with FileStorage::writeComment's "// ..." lines) and XML
//   (<opencv_storage>, type_id="opencv-matrix"), base64 data (FileStorage::BASE64) included:
//   camera_matrix | cameraMatrix | K, distortion_coefficients | distCoeffs | D, optional R, P,
//   image_width, image_height, distortion_model, fisheye_model (OpenCV's calibration sample: 1 =
//   fisheye); stereo files with M1 D1 [R1 P1] / M2 D2 [R2 P2];
// - OpenCV's stereo sample's two files, intrinsics.yml (M1 D1 M2 D2) and extrinsics.yml (R T R1 R2
//   P1 P2 Q), given as "INTRINSICS,EXTRINSICS" (then :left / :right);
// - ROS camera_info YAML: camera_matrix, distortion_model (plumb_bob | rational_polynomial |
//   equidistant), distortion_coefficients, rectification_matrix, projection_matrix;
// - ROS camera_calibration INI (ost.txt, camera_calibration_parsers' .ini): [image] width height,
//   a camera section with camera matrix, distortion, rectification, projection; the stereo ost.txt's
//   two sections .../left and .../right are a stereo file.
// The file kind is detected from the content ('<' XML, '{' JSON, a first "[section]" line INI, else
// YAML); images, archives and other binary data are named as such, with what is supported.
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

// Calibration files are small (the largest real ones, base64 stereo files, are a few KB); a file
// larger than this is refused before it is read (a regular file by its size, anything else such
// as /dev/zero or a pipe after kMaxCalibrationBytes + 1 bytes), and nesting deeper than 64 levels
// is refused by the readers.
constexpr long long kMaxCalibrationBytes = 16LL << 20;

// Reads and parses a file; "INTRINSICS,EXTRINSICS" (when no file has that name) reads both and
// takes the entries of the two together (a key in both is an error).
Calibration read_calibration(const std::string& path, const CalibrationRequest& request);

}  // namespace rt_resample
