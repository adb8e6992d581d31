// Atomic, non-destructive output files: every file is written to a temporary file in the target's
// folder and renamed over the target once complete, so a reader never sees a partial file and a
// failed or interrupted write leaves no file behind. Temporary files are registered so that
// SIGINT, SIGTERM and SIGHUP remove them (install_interrupt_cleanup) before the process dies.
#pragma once

#include <string>

namespace meshfix_vol {

// A fresh temporary path beside `target`, keeping its extension (the writers choose the format
// by it): "dir/out.mesh" -> "dir/.out.tmp-<pid>-<n>.mesh". Registered for interrupt cleanup.
std::string make_temp_path(const std::string& target);
// Registers a temporary path chosen by the caller (e.g. the .ele/.face siblings a writer derives
// from a temporary .node path) for interrupt cleanup.
void track_temp(const std::string& tmp);
// Renames `tmp` over `target` (atomic within a folder) and unregisters it; MeshIoError on failure
// (tmp is then removed).
void commit_temp(const std::string& tmp, const std::string& target);
// Removes `tmp` if it exists and unregisters it.
void remove_temp(const std::string& tmp);
// Removes every registered temporary file (async-signal-safe; also used on error paths).
void remove_all_temps();
// SIGINT, SIGTERM, SIGHUP: remove every registered temporary file, then die by the signal.
void install_interrupt_cleanup();
// `content` to `target` through a temporary file and a rename; MeshIoError on failure, in which
// case neither the temporary file nor a partial target exists (an earlier target is kept).
// `shown`: the name errors give (default: target), e.g. the final path when target is itself a
// temporary file.
void write_file_atomically(const std::string& target, const std::string& content, const std::string& shown = "");

}  // namespace meshfix_vol
