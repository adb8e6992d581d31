// The two generated files rt_resample takes from qi-design: a C++17 header (KernelDef table, see
// rt_resample/include/rt_resample/kernel_def.h) and its JSON twin holding the same data plus
// report-only fields. Both are pure functions of the records, byte for byte reproducible.
#pragma once

#include <string>
#include <vector>

#include "qi_design/kernel_record.h"

namespace qi_design {

std::string kernel_header_text(const std::vector<KernelRecord>& records);
std::string kernel_json_text(const std::vector<KernelRecord>& records);

// %.17g, the shortest form that round-trips a double.
std::string format_double(double v);

}  // namespace qi_design
