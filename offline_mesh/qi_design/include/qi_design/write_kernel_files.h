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

// Writes text to path through a temporary file in the same directory renamed over path only
// when the write fully succeeded. Throws std::runtime_error with the reason otherwise.
void write_file_atomically(const std::string& path, const std::string& text);
// Several files: all temporaries are written first, then renamed, so a failed write leaves every
// destination untouched.
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& path_and_text);

// %.17g, the shortest form that round-trips a double.
std::string format_double(double v);

}  // namespace qi_design
