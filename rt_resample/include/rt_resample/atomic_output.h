// Atomic, non-destructive output files: the one facility every qiwarp tool writes its files
// through (images, Y4M and PNG sinks, meshes, reports, generated headers).
//
// The rule, the same in every tool:
//   - before any long work, check_outputs() refuses an output that is one of the run's inputs
//     (the same device and inode, also through a symlink or a hard link) and an output that
//     already exists unless the tool was given --overwrite: both are usage errors (exit 2);
//   - every file is written to a temporary file in its target's folder, flushed to disk (fsync)
//     and renamed over the target once complete, so a reader never sees a partial file and a
//     failed write leaves no file behind (an earlier target is kept until the rename);
//   - install_interrupt_cleanup(): SIGINT, SIGTERM and SIGHUP remove the temporary files of the
//     writes in progress (async-signal-safe: fixed storage, unlink only) and the process then dies
//     of the signal as before.
// POSIX only (no library beyond the C++ standard library): it lives beside the command-line
// grammar (rt_resample/cli.h) so that every tool links it without new dependencies.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace rt_resample::cli {

// The help line of every tool's --overwrite flag (one wording everywhere).
inline constexpr const char* kOverwriteHelp =
    "replace existing output files (without it a run whose output exists is refused before any work: exit 2)";

// A file that could not be written (exit 1), naming the path and the reason.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---- Before any work -----------------------------------------------------------------------

// True when both paths exist and name the same file (device and inode after following symlinks:
// a symlink or a hard link to the other counts).
bool same_file(const std::string& a, const std::string& b);

// Throws cli::UsageError (exit 2) when an output is one of `inputs` ("OUT is the input file;
// refusing to overwrite it", naming the input when it is reached through another name) or, unless
// `overwrite`, when an output exists ("OUT exists; pass --overwrite to replace it"). Outputs ""
// and "-" (stdout) are skipped, and so are an existing FIFO or character device and paths under
// /dev/ such as /dev/stdout (streams, not files to replace).
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs, bool overwrite);

// Throws OutputError("TARGET: cannot create (REASON)") when no file can be created in target's
// folder (no such folder, permission denied, read-only file system): a hidden probe file is
// created there and removed at once.
void check_output_folder(const std::string& target);

// ---- Temporary files -----------------------------------------------------------------------

// A fresh temporary path beside `target`, keeping its extension (some writers choose the format
// by it): "dir/out.mesh" -> "dir/.out.tmp-<pid>-<n>.mesh". Registered for interrupt cleanup.
std::string make_temp_path(const std::string& target);
// Registers a temporary path chosen by the caller (e.g. the .ele/.face siblings a writer derives
// from a temporary .node path) for interrupt cleanup.
void track_temp(const std::string& tmp);
// Flushes `tmp` to disk (fsync), renames it over `target` (atomic within a folder) and
// unregisters it; OutputError on failure, and `tmp` is then removed.
void commit_temp(const std::string& tmp, const std::string& target);
// Removes `tmp` if it exists and unregisters it.
void remove_temp(const std::string& tmp);
// Removes every registered temporary file of this process (async-signal-safe).
void remove_all_temps();
// SIGINT, SIGTERM, SIGHUP: remove every registered temporary file, then die by the signal.
void install_interrupt_cleanup();

// ---- Whole files ---------------------------------------------------------------------------

// `content` to `target` through a temporary file and a rename; OutputError on failure, in which
// case neither the temporary file nor a partial target exists (an earlier target is kept).
// `shown`: the name errors give (default: target), e.g. the final path when target is itself a
// temporary file.
void write_file_atomically(const std::string& target, const std::string& content, const std::string& shown = "");
// Several files, all or nothing: every temporary file is written first, then all are renamed.
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& target_and_content);

// A file written by a stream: a temporary file beside `target` until commit() renames it into
// place; destroyed uncommitted (an exception, an early return) it removes the temporary file.
class AtomicFile {
 public:
  // Throws OutputError("TARGET: cannot create (REASON)").
  explicit AtomicFile(std::string target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* stream() const { return f_; }  // buffered; null after commit()/discard()
  int fd() const;
  const std::string& target() const { return target_; }
  const std::string& temp_path() const { return tmp_; }
  // Flushes, fsyncs, closes and renames over the target; OutputError("TARGET: write failed
  // (REASON)") when any step fails (the temporary file is then removed).
  void commit();
  // Closes and removes the temporary file (no-op after commit()).
  void discard();

 private:
  std::string target_, tmp_;
  std::FILE* f_ = nullptr;
};

}  // namespace rt_resample::cli
