// fuzz_calib_json: OpenCV FileStorage JSON (config::parse_json, // comments, $base64$ strings).
#include "calib_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  qiwarp_fuzz::fuzz_calibration(data, size, qiwarp_fuzz::CalibSyntax::kJson);
  return 0;
}
