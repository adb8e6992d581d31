// meshfix-vol --batch: the driver. Each input file runs as `meshfix-vol FILE -o OUT --report R
// [per-file options]` in a child process of this same binary (spawn_self), never in this
// process: a crash or an abort in TetGen, an out-of-memory kill or a hang (--file-seconds) in one
// file then ends that child only, --jobs N is N children, and the per-file limits are process
// limits. The child's report is what the summary reads; its stderr is the file's log.
#include "batch_main.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "batch_inputs.h"
#include "batch_row.h"
#include "batch_summary.h"
#include "meshfix_vol/pipeline.h"  // json_text
#include "remove_orphan_temps.h"
#include "rt_resample/atomic_output.h"
#include "rt_resample/cli.h"
#include "spawn_self.h"

namespace meshfix_vol {
namespace {

namespace cli = rt_resample::cli;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_stop_signal(int sig) { g_signal = sig; }

constexpr double kGraceSeconds = 10;      // SIGTERM, then SIGKILL after this long
constexpr double kHeartbeatSeconds = 30;  // a "still running" line per running file

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string signal_name(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGABRT: return "SIGABRT";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    default: return "signal " + std::to_string(sig);
  }
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r' || s.back() == '\n')) s.pop_back();
  size_t b = 0;
  while (b < s.size() && (s[b] == ' ' || s[b] == '\r')) ++b;  // a terminal bar's "\r"
  return s.substr(b);
}

// The child's own explanation in its log: its last "meshfix-vol: ..." line, else its last line.
std::string log_reason(const std::string& log) {
  std::istringstream in(log);
  std::string line, last, last_tool;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty()) continue;
    last = line;
    if (line.rfind("meshfix-vol", 0) == 0) last_tool = line;
  }
  return last_tool.empty() ? last : last_tool;
}

// The stage a progress line names ("[omega  ] ..." -> "omega").
std::string line_stage(const std::string& line) {
  if (line.size() < 3 || line[0] != '[') return "";
  const size_t close = line.find(']');
  return close == std::string::npos ? "" : trim(line.substr(1, close - 1));
}

// A progress line without its bar: "[psi    ] #####----- 42% step 3/31" -> "psi 42% step 3/31".
std::string progress_text(const std::string& line) {
  const std::string stage = line_stage(line);
  if (stage.empty()) return line;
  size_t i = line.find(']') + 1;
  while (i < line.size() && (line[i] == ' ' || line[i] == '#' || line[i] == '-')) ++i;
  std::string rest = line.substr(i);
  // collapse the padding the bar leaves between the percentage and the note
  std::string out;
  for (char ch : rest)
    if (!(ch == ' ' && !out.empty() && out.back() == ' ')) out += ch;
  return stage + " " + trim(out);
}

// The per-file command line: the batch's own options (with their values) are taken out, the
// rest is passed to every file's run as it is.
struct SplitArgs {
  std::vector<std::string> own = {"meshfix-vol --batch"}, pass;
  std::string refused;  // a per-file option that has no meaning in a batch
};

SplitArgs split_args(int argc, char** argv) {
  static const std::set<std::string> own_values = {"--batch", "-o", "--jobs", "--format", "--file-seconds", "--file-memory"};
  static const std::set<std::string> own_flags = {"--overwrite", "-q", "--quiet", "-h", "--help", "--version"};
  static const std::set<std::string> refused = {"--report", "--keep-intermediate", "--check", "--against"};
  SplitArgs s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const std::string name = a.rfind("--", 0) == 0 ? a.substr(0, a.find('=')) : a;
    if (own_values.count(name)) {
      s.own.push_back(a);
      if (name == a && i + 1 < argc) s.own.push_back(argv[++i]);
    } else if (own_flags.count(name)) {
      s.own.push_back(a);
    } else if (refused.count(name)) {
      if (s.refused.empty()) s.refused = name;
    } else {
      s.pass.push_back(a);
    }
  }
  // "meshfix-vol --batch --help": the help (not a folder named --help), whatever else is there.
  for (int i = 1; i < argc; ++i)
    for (const char* h : {"--help", "-h", "--version"})
      if (std::strcmp(argv[i], h) == 0) s.own = {s.own[0], h};
  return s;
}

// Runs the per-file options through meshfix-vol's own parser once, before any file: a child on
// an input that cannot exist. A usage error there (exit 2) is the batch's usage error; any other
// outcome means the options parsed (the child then fails to read the input: exit 1).
std::optional<std::string> check_per_file_options(const std::vector<std::string>& pass, const std::string& format) {
  std::vector<std::string> args = pass;
  for (const char* a : {"-q", "-o"}) args.push_back(a);
  args.push_back("/dev/null/meshfix-vol-batch-probe." + format);
  args.push_back("/dev/null/meshfix-vol-batch-probe.off");
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return std::string("cannot check the per-file options: pipe failed");
  const pid_t pid = spawn_self(args, fds[1]);
  ::close(fds[1]);
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t r = ::read(fds[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    out.append(buf, static_cast<size_t>(r));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 1) return std::nullopt;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 2) return "per-file options: " + log_reason(out);
  return "cannot check the per-file options (the probe run ended with status " + std::to_string(status) + "): " +
         log_reason(out);
}

// The report of a run that ended without writing its own (crashed, killed, timeout, refused):
// the outcome keys of report_json() (status, failed_stage, message, stage_seconds, stages,
// written, omega), the exit status, and who wrote it.
std::string dead_run_report(const BatchRow& row) {
  std::string times, stages;
  for (const auto& [name, sec] : row.stage_seconds) {
    times += (times.empty() ? "" : ", ") + json_text(name) + ": " + cli::number_text(sec);
    stages += (stages.empty() ? "" : ", ") + std::string("{\"name\": ") + json_text(name) + ", \"outcome\": \"ok\"}";
  }
  if (!row.failed_stage.empty())
    stages += (stages.empty() ? "" : ", ") + std::string("{\"name\": ") + json_text(row.failed_stage) +
              ", \"outcome\": \"failed\"}";
  return "{\n  \"status\": " + json_text(row.verdict) + ",\n  \"failed_stage\": " +
         (row.failed_stage.empty() ? std::string("null") : json_text(row.failed_stage)) + ",\n  \"message\": " +
         json_text(row.reason) + ",\n  \"exit\": " + json_text(row.exit) + ",\n  \"seconds\": " +
         cli::number_text(row.seconds) + ",\n  \"stage_seconds\": {" + times + "},\n  \"stages\": [" + stages +
         "],\n  \"written\": [],\n  \"omega\": null,\n  \"written_by\": \"meshfix-vol --batch: the run ended "
         "without its report\"\n}\n";
}

struct Running {
  size_t index = 0;
  pid_t pid = -1;
  std::string log_tmp, log_final, report;
  int log_read_fd = -1;
  std::string partial, last_line;  // the log's unfinished line, its last progress line
  std::vector<std::pair<std::string, double>> stage_seconds;  // from its "[stage] done in S s" lines
  Clock::time_point start, last_beat, term_at;
  bool timed_out = false, term_sent = false, kill_sent = false;
  std::vector<std::string> earlier;  // what an earlier run of this file wrote (--overwrite)
};

class Batch {
 public:
  Batch(std::string in_dir, std::string out_dir, std::vector<std::string> files, std::vector<std::string> pass,
        std::string format, int jobs, double file_seconds, long long file_memory, bool overwrite, bool quiet)
      : in_dir_(std::move(in_dir)), out_dir_(std::move(out_dir)), files_(std::move(files)), pass_(std::move(pass)),
        format_(std::move(format)), jobs_(jobs), file_seconds_(file_seconds), file_memory_(file_memory),
        overwrite_(overwrite), quiet_(quiet), rows_(files_.size()) {}

  // Runs every file; returns the rows (interrupted: the signal, rows of unfinished files unset).
  int run();
  const std::vector<BatchRow>& rows() const { return rows_; }
  int finished() const { return finished_; }

 private:
  std::string path(const std::string& name) const { return (fs::path(out_dir_) / name).string(); }
  std::string tag(size_t i) const {
    char b[32];
    const int w = static_cast<int>(std::to_string(files_.size()).size());
    std::snprintf(b, sizeof b, "[%*zu/%zu] ", w, i + 1, files_.size());
    return b + files_[i] + ": ";
  }
  void say(const std::string& line) const {
    if (quiet_) return;
    std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
  }
  bool keep_earlier(size_t i);
  void start(size_t i);
  void read_log(Running& r, bool all);
  void finish(Running& r, int status);

  std::string in_dir_, out_dir_;
  std::vector<std::string> files_, pass_;
  std::string format_;
  int jobs_;
  double file_seconds_;
  long long file_memory_;
  bool overwrite_, quiet_;
  std::vector<BatchRow> rows_;
  std::vector<Running> running_;
  int finished_ = 0;
};

// Without --overwrite, a file whose report, log or output exists keeps them: its row is the
// earlier report's (a rerun after an interrupt does only the rest).
bool Batch::keep_earlier(size_t i) {
  const std::string& f = files_[i];
  const std::string report = path(f + ".json"), log = path(f + ".log"), out = path(f + "." + format_);
  std::string existing;
  for (const std::string& p : {report, log, out})
    if (existing.empty() && fs::exists(p)) existing = p;
  if (overwrite_ || existing.empty()) return false;
  BatchRow& row = rows_[i];
  row.file = f;
  row.kept = true;
  row.exit = "kept";
  try {
    if (!fs::exists(report)) throw std::runtime_error("no report " + report);
    read_batch_report(read_text(report), row);
    row.kept = true;
    say(tag(i) + "kept: an earlier run's outputs (" + row.verdict + "); --overwrite redoes it");
  } catch (const std::exception& e) {
    row.verdict = "refused";
    row.ok = false;
    row.reason = existing + " exists but the earlier report is missing or unreadable (" + e.what() +
                 "); pass --overwrite to redo this file";
    say(tag(i) + "refused: " + row.reason);
  }
  ++finished_;
  return true;
}

void Batch::start(size_t i) {
  const std::string& f = files_[i];
  Running r;
  r.index = i;
  r.report = path(f + ".json");
  r.log_final = path(f + ".log");
  if (overwrite_ && fs::exists(r.report)) {
    BatchRow earlier;
    try {
      read_batch_report(read_text(r.report), earlier);
      r.earlier = earlier.written;
    } catch (const std::exception&) {
    }
    r.earlier.push_back(r.report);
  }
  // The child's stderr goes to a temporary file beside the log, renamed into place when the
  // child has ended (never a partial log under the final name).
  r.log_tmp = cli::make_temp_path(r.log_final);
  const int wfd = ::open(r.log_tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (wfd < 0) throw cli::OutputError(r.log_final + ": cannot create (" + std::strerror(errno) + ")");
  r.log_read_fd = ::open(r.log_tmp.c_str(), O_RDONLY | O_CLOEXEC);
  std::vector<std::string> args = {(fs::path(in_dir_) / f).string(), "-o", path(f + "." + format_), "--report", r.report};
  if (overwrite_) args.push_back("--overwrite");
  args.insert(args.end(), pass_.begin(), pass_.end());
  try {
    r.pid = spawn_self(args, wfd, file_memory_);
  } catch (...) {
    ::close(wfd);
    throw;
  }
  ::close(wfd);
  r.start = r.last_beat = Clock::now();
  say(tag(i) + "start (pid " + std::to_string(r.pid) + ")");
  running_.push_back(std::move(r));
}

// New lines of the child's log: stage completions are shown as they come ("[phi    ] done in
// 0.05 s"), the last line is kept for the heartbeat and the timeout message.
void Batch::read_log(Running& r, bool all) {
  if (r.log_read_fd < 0) return;
  char buf[8192];
  for (;;) {
    const ssize_t n = ::read(r.log_read_fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    r.partial.append(buf, static_cast<size_t>(n));
    if (!all && n < static_cast<ssize_t>(sizeof buf)) break;
  }
  size_t nl;
  while ((nl = r.partial.find('\n')) != std::string::npos) {
    const std::string line = trim(r.partial.substr(0, nl));
    r.partial.erase(0, nl + 1);
    if (line.empty()) continue;
    r.last_line = line;
    const size_t done = line.find("] done in ");
    if (done != std::string::npos) {
      say(tag(r.index) + line);
      r.stage_seconds.emplace_back(line_stage(line), std::atof(line.c_str() + done + 10));
    }
  }
}

void Batch::finish(Running& r, int status) {
  read_log(r, true);
  if (r.log_read_fd >= 0) ::close(r.log_read_fd);
  r.log_read_fd = -1;
  // A child that could not clean up (SIGKILL, a crash) leaves its temporary files.
  remove_orphan_temps(out_dir_, r.pid);
  BatchRow& row = rows_[r.index];
  row.file = files_[r.index];
  row.seconds = since(r.start);
  const std::string log = read_text(r.log_tmp);
  const bool signalled = WIFSIGNALED(status);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  bool have_report = false;
  if (!signalled && !r.timed_out && fs::exists(r.report)) {
    try {
      read_batch_report(read_text(r.report), row);
      have_report = true;
    } catch (const std::exception& e) {
      row.reason = r.report + ": " + e.what();
    }
  }
  row.exit = signalled ? signal_name(WTERMSIG(status)) : std::to_string(code);
  const std::string stage = line_stage(r.last_line);
  const std::string in_stage = stage.empty() ? "" : " (in stage " + stage + ")";
  if (r.timed_out) {
    row.verdict = "timeout";
    row.exit = "timeout";
    row.failed_stage = stage;
    row.reason = "stopped after the --file-seconds budget of " + cli::number_text(file_seconds_) + " s" + in_stage +
                 (r.last_line.empty() ? "" : "; last progress: " + progress_text(r.last_line));
  } else if (signalled) {
    const int sig = WTERMSIG(status);
    row.verdict = sig == SIGKILL ? "killed" : "crashed";
    row.failed_stage = stage;
    row.reason = "the run died by " + signal_name(sig) + in_stage +
                 (sig == SIGKILL ? " (out of memory? --file-memory sets a limit)" : "") + "; log: " + r.log_final;
  } else if (!have_report) {
    row.verdict = code == 2 ? "refused" : "failed";
    if (row.reason.empty()) row.reason = log_reason(log);
  }
  if (!have_report) {
    row.ok = false;
    row.stage_seconds = r.stage_seconds;  // how far it got
  }
  // A run that died leaves no report: what an earlier run of this file wrote would stand beside
  // this run's log as if it were its result; it goes (with --overwrite only: without it, a file
  // with an earlier result is never run).
  if (!have_report)
    for (const std::string& p : r.earlier) {
      std::error_code ec;
      fs::remove(p, ec);
    }
  // ... and the batch writes the report the run could not: every file has one (a rerun without
  // --overwrite keeps this result like any other), in the keys of meshfix-vol's own report.
  if (!have_report) {
    try {
      cli::write_file_atomically(r.report, dead_run_report(row));
    } catch (const std::exception& e) {
      say(tag(r.index) + e.what());
    }
  }
  try {
    cli::commit_temp(r.log_tmp, r.log_final);
  } catch (const std::exception& e) {
    say(tag(r.index) + e.what());
  }
  ++finished_;
  char head[96];
  std::snprintf(head, sizeof head, "%s (exit %s) in %.1f s", row.verdict.c_str(), row.exit.c_str(), row.seconds);
  std::string what;
  if (row.ok) {
    if (row.faces) what += std::to_string(*row.faces) + " faces, ";
    if (row.pairs) what += std::to_string(*row.pairs) + " intersecting pairs, ";
    if (!row.repairs.empty()) what += "repairs: " + row.repairs + ", ";
    if (row.tets) what += std::to_string(*row.tets) + " tets, ";
    if (row.min_dihedral_deg) what += "min dihedral " + cli::number_text(*row.min_dihedral_deg) + " deg, ";
    if (what.size() >= 2) what.resize(what.size() - 2);
  } else {
    what = (row.failed_stage.empty() ? "" : row.failed_stage + ": ") + row.reason;
    if (what.size() > 200) what = what.substr(0, 197) + "...";
  }
  say(tag(r.index) + head + (what.empty() ? "" : ": " + what));
}

int Batch::run() {
  std::vector<size_t> queue;
  for (size_t i = 0; i < files_.size(); ++i)
    if (!keep_earlier(i)) queue.push_back(i);
  size_t next = 0;
  Clock::time_point stop_at{};
  bool stopping = false;
  while (true) {
    if (g_signal && !stopping) {
      stopping = true;
      stop_at = Clock::now();
      say("meshfix-vol --batch: " + signal_name(g_signal) + ": stopping " + std::to_string(running_.size()) +
          " running file(s)");
      for (Running& r : running_) ::kill(-r.pid, SIGTERM);
    }
    while (!stopping && running_.size() < static_cast<size_t>(jobs_) && next < queue.size()) {
      const size_t i = queue[next++];
      try {
        start(i);
      } catch (const std::exception& e) {  // no process or no log for this file: it fails alone
        BatchRow& row = rows_[i];
        row.file = files_[i];
        row.verdict = "failed";
        row.exit = "-";
        row.reason = std::string("could not start its run: ") + e.what();
        ++finished_;
        say(tag(i) + row.verdict + ": " + row.reason);
      }
    }
    if (running_.empty() && (stopping || next >= queue.size())) break;
    // Children that ended.
    for (size_t k = 0; k < running_.size();) {
      int status = 0;
      const pid_t got = ::waitpid(running_[k].pid, &status, WNOHANG);
      if (got == running_[k].pid) {
        if (stopping && WIFSIGNALED(status)) {  // stopped: its partial log goes, its earlier outputs stay
          read_log(running_[k], true);
          if (running_[k].log_read_fd >= 0) ::close(running_[k].log_read_fd);
          remove_orphan_temps(out_dir_, running_[k].pid);
          cli::remove_temp(running_[k].log_tmp);
        } else {
          finish(running_[k], status);
        }
        running_.erase(running_.begin() + static_cast<long>(k));
      } else {
        ++k;
      }
    }
    for (Running& r : running_) {
      read_log(r, false);
      const double age = since(r.start);
      if (!stopping && file_seconds_ > 0 && age > file_seconds_ && !r.term_sent) {
        r.timed_out = r.term_sent = true;
        r.term_at = Clock::now();
        say(tag(r.index) + "over the --file-seconds budget (" + cli::number_text(file_seconds_) + " s): stopping it");
        ::kill(-r.pid, SIGTERM);
      }
      const bool grace_over = (r.term_sent && since(r.term_at) > kGraceSeconds) ||
                              (stopping && since(stop_at) > kGraceSeconds);
      if (grace_over && !r.kill_sent) {
        r.kill_sent = true;
        ::kill(-r.pid, SIGKILL);
      }
      if (!stopping && since(r.last_beat) >= kHeartbeatSeconds) {
        r.last_beat = Clock::now();
        char b[32];
        std::snprintf(b, sizeof b, "running %.0f s", age);
        say(tag(r.index) + b + (r.last_line.empty() ? "" : ": " + progress_text(r.last_line)));
      }
    }
    ::poll(nullptr, 0, 50);
  }
  return stopping ? static_cast<int>(g_signal) : 0;
}

}  // namespace

int batch_main(int argc, char** argv) {
  const SplitArgs split = split_args(argc, argv);
  std::string in_dir, out_dir, format = "mesh";
  int jobs = 1;
  double file_seconds = 0;
  long long file_memory = 0;
  bool overwrite = false, quiet = false;
  cli::Parser p("meshfix-vol --batch",
                "meshfix-vol --batch IN_DIR -o OUT_DIR [--jobs N] [--format mesh|msh|vtk|node]\n"
                "            [--file-seconds S] [--file-memory MB] [--overwrite] [per-file options]",
                "Runs meshfix-vol on every mesh file (.obj .off .ply .stl, any case) directly in IN_DIR (not in\n"
                "subfolders), each in a process of its own (--jobs at a time). For IN_DIR/NAME it writes\n"
                "OUT_DIR/NAME.<format> (or NAME.invalid.<format>, the best attempt), NAME.json (the report) and\n"
                "NAME.log (the run's messages), then OUT_DIR/summary.csv and summary.json and a table on stderr.\n"
                "Every other option (e.g. --repair, --omega-seconds) is passed to each file's run; --report,\n"
                "--keep-intermediate and --check are not allowed. A file whose outputs exist is kept (its row is\n"
                "its report's) unless --overwrite.");
  p.text("--batch", "IN_DIR", "the folder of input meshes", &in_dir)
      .text("-o", "OUT_DIR", "the output folder (created if missing; not IN_DIR)", &out_dir)
      .integer("--jobs", "N", "files run at once (each a process)", &jobs, 1, 256)
      .text("--format", "FMT", "mesh (Medit) | msh (Gmsh 2.2) | vtk (legacy VTK) | node (TetGen .node/.ele/.face)",
            [&](const std::string& v) {
              if (v != "mesh" && v != "msh" && v != "vtk" && v != "node")
                throw std::invalid_argument("wants mesh, msh, vtk or node, got '" + v + "'");
              format = v;
            },
            "mesh")
      .number("--file-seconds", "S", "wall-clock budget of each file (0: none); a run over it is stopped (timeout)",
              &file_seconds, cli::Range::at_least(0))
      .integer("--file-memory", "MB", "address-space limit of each file's process (0: none)", &file_memory, 0,
               1LL << 30)
      // Not cli::kOverwriteHelp: without --overwrite the batch keeps a file's earlier outputs and
      // goes on (its row is "kept"), where a single run refuses with exit 2, as that text says.
      .flag("--overwrite", "redo files whose outputs exist (passed to each run: it replaces them)", &overwrite)
      .flag("-q,--quiet", "no progress lines (the summary table is still printed)", &quiet)
      .epilog("exit status: 0 every file succeeded (valid; with --stop-after tets: written), 1 some file did not "
              "(rejected, unreadable, no valid map, crashed, timeout, refused) or IN_DIR holds no mesh file, 2 usage "
              "error (also in the per-file options); interrupted (SIGINT, SIGTERM, SIGHUP): the running files are "
              "stopped and leave nothing, finished ones are complete, and the batch dies by the signal.");
  std::vector<const char*> own;
  for (const std::string& a : split.own) own.push_back(a.c_str());
  if (auto rc = p.parse(static_cast<int>(own.size()), own.data())) return *rc;
  if (!split.refused.empty())
    return p.usage_error(split.refused + " is not allowed with --batch (each file gets OUT_DIR/NAME.json; "
                                         "--check works on one output)");
  if (in_dir.empty()) return p.usage_error("no input folder (--batch IN_DIR)");
  if (out_dir.empty()) return p.usage_error("no output folder (-o OUT_DIR)");
  std::vector<std::string> files;
  try {
    files = batch_inputs(in_dir);
  } catch (const std::exception& e) {
    return p.usage_error(e.what());
  }
  {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (!fs::is_directory(out_dir, ec)) return p.usage_error(out_dir + ": cannot create the output folder");
    if (fs::equivalent(in_dir, out_dir, ec))
      return p.usage_error("OUT_DIR is IN_DIR: the outputs (NAME.repaired.off ...) would be inputs of the next run");
  }
  if (auto err = check_per_file_options(split.pass, format)) return p.usage_error(*err);
  if (files.empty()) {
    std::fprintf(stderr, "meshfix-vol --batch: no mesh file (.obj .off .ply .stl) in %s\n", in_dir.c_str());
    return 1;
  }
  try {
    cli::check_output_folder(out_dir + "/summary.csv");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshfix-vol --batch: %s\n", e.what());
    return 1;
  }
  // Not cli::install_interrupt_cleanup(): that handler removes the temporary files and dies at
  // once, but the batch must outlive the signal: stop starting files, SIGTERM its children and
  // wait for them (they remove their own temporary files), remove their partial logs, say how
  // many finished, and only then die by the signal (below). The handler only records it.
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
  if (!quiet) {
    std::string opts;
    for (const std::string& a : split.pass) opts += " " + a;
    std::fprintf(stderr, "meshfix-vol --batch: %zu file(s) in %s -> %s (.%s), %d job(s)%s%s\n", files.size(),
                 in_dir.c_str(), out_dir.c_str(), format.c_str(), jobs, opts.empty() ? "" : "; per file:",
                 opts.c_str());
  }
  Batch batch(in_dir, out_dir, files, split.pass, format, jobs, file_seconds, file_memory, overwrite, quiet);
  const int sig = batch.run();
  if (sig) {
    cli::remove_all_temps();
    std::fprintf(stderr,
                 "meshfix-vol --batch: interrupted by %s: %d of %zu file(s) finished (complete outputs); the "
                 "unfinished ones left nothing; run again without --overwrite to do the rest\n",
                 signal_name(sig).c_str(), batch.finished(), files.size());
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return 128 + sig;
  }
  const std::vector<BatchRow>& rows = batch.rows();
  const long long ok = std::count_if(rows.begin(), rows.end(), [](const BatchRow& r) { return r.ok; });
  // The summary is rebuilt from every file's report on each run (a rerun's kept rows included),
  // so it always describes the folder: both files replaced together, never one of them.
  try {
    cli::write_files_atomically({{out_dir + "/summary.csv", batch_summary_csv(rows)},
                                 {out_dir + "/summary.json", batch_summary_json(rows, in_dir, out_dir)}});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshfix-vol --batch: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "\n%s\nmeshfix-vol --batch: %lld of %zu file(s) succeeded; summary: %s/summary.csv, %s/summary.json\n",
               batch_summary_table(rows).c_str(), ok, rows.size(), out_dir.c_str(), out_dir.c_str());
  return ok == static_cast<long long>(rows.size()) ? 0 : 1;
}

}  // namespace meshfix_vol
