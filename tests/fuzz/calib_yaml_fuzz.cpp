// fuzz_calib_yaml: OpenCV FileStorage YAML and ROS camera_info YAML (config::parse_yaml: block and
// flow collections, tags, base64 !!binary blocks).
#include "calib_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  qiwarp_fuzz::fuzz_calibration(data, size, qiwarp_fuzz::CalibSyntax::kYaml);
  return 0;
}
