// meshfix-vol --batch: one row of the summary, read from a file's report.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace meshfix_vol {

struct BatchRow {
  std::string file;     // the input's name in IN_DIR
  // The report's status (valid, written, no_valid_map, invalid_input, unreadable, failed) or,
  // without a report: crashed, killed, timeout, refused (the run would not start), interrupted.
  std::string verdict;
  std::string exit;     // the child's exit status ("0", "1", "2"), signal ("SIGSEGV") or "timeout"
  bool ok = false;      // valid (or written, with --stop-after)
  bool kept = false;    // an earlier run's outputs, kept (no --overwrite): the row is its report's
  std::optional<long long> faces, pairs, tets;  // unknown (null) when the stage did not run
  std::optional<double> min_dihedral_deg;
  std::string repairs;  // "" when --repair did not run, "none", or "weld 12, holes 1, ..."
  std::vector<std::pair<std::string, double>> stage_seconds;  // the stages that completed
  std::string failed_stage, reason;
  double seconds = 0;   // the child's wall time (this run; 0 when kept)
  std::vector<std::string> written;  // the files the run wrote (its report's "written")
};

// Fills `row` from the text of a meshfix-vol report (--report): verdict, ok, counts, stage
// seconds, failed stage, written files, the repairs and the reason (the message; for Ω failures
// the path, the s reached and Ω's reason). Throws std::runtime_error when the text is not such a
// report.
void read_batch_report(const std::string& json, BatchRow& row);

}  // namespace meshfix_vol
