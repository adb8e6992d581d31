// fuzz_calib_xml: OpenCV FileStorage XML (config::parse_xml: elements, attributes, type_id,
// base64).
#include "calib_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  qiwarp_fuzz::fuzz_calibration(data, size, qiwarp_fuzz::CalibSyntax::kXml);
  return 0;
}
