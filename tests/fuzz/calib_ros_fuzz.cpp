// fuzz_calib_ros: ROS camera_calibration INI / ost.txt (mono and stereo sections).
#include "calib_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  qiwarp_fuzz::fuzz_calibration(data, size, qiwarp_fuzz::CalibSyntax::kIni);
  return 0;
}
