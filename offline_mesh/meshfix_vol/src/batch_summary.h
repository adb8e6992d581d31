// meshfix-vol --batch: the summary of a batch, as CSV, JSON and a table for the terminal. The
// three show the same rows and columns: file, verdict, exit, faces, intersecting pairs, repairs,
// each stage's seconds, tets, min dihedral angle, wall seconds, kept, failed stage, reason.
#pragma once

#include <string>
#include <vector>

#include "batch_row.h"

namespace meshfix_vol {

// The stages that have a time in some row, in pipeline order (repair, check, phi, psi, measure,
// tets, omega), then any other in the order met.
std::vector<std::string> batch_stage_columns(const std::vector<BatchRow>& rows);
// One header line, one line per row; fields with commas, quotes or line breaks quoted (RFC 4180);
// unknown values empty.
std::string batch_summary_csv(const std::vector<BatchRow>& rows);
// {"in_dir", "out_dir", "files", "succeeded", "failed", "rows": [{...}]}; unknown values null.
std::string batch_summary_json(const std::vector<BatchRow>& rows, const std::string& in_dir, const std::string& out_dir);
// Aligned columns for stderr; the reason cut to `reason_width` characters ("..." marks a cut);
// unknown values "-".
std::string batch_summary_table(const std::vector<BatchRow>& rows, size_t reason_width = 72);

}  // namespace meshfix_vol
