#include "rt_resample/atomic_output.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

#include "rt_resample/cli.h"

namespace rt_resample::cli {
namespace {

// Fixed storage so that the signal handler touches no allocator: a slot is live when its flag is
// set, and its path is complete before the flag is. The owner's pid keeps a forked child (e.g.
// meshfix-vol's TetGen worker) that gets a signal from removing its parent's files.
constexpr int kSlots = 256;
constexpr size_t kPathMax = 4096;
char g_path[kSlots][kPathMax];
volatile std::sig_atomic_t g_live[kSlots];
pid_t g_owner[kSlots];
std::atomic<unsigned> g_counter{0};

std::string reason(int e) { return std::strerror(e); }

void forget_temp(const std::string& p) {
  for (int i = 0; i < kSlots; ++i)
    if (g_live[i] && p == g_path[i]) g_live[i] = 0;
}

extern "C" void on_interrupt(int sig) {
  remove_all_temps();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// fsync, tolerating files that cannot be synced (a FIFO or a character device given as a target:
// EINVAL / EROFS), which have nothing to lose.
bool sync_fd(int fd) { return ::fsync(fd) == 0 || errno == EINVAL || errno == EROFS; }

bool write_all(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      if (w == 0) errno = EIO;
      return false;
    }
    p += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

// The temporary file's content: opened, written, synced and closed. "" on success, else the
// error text after the file's name.
std::string write_temp(const std::string& tmp, const std::string& content) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) return ": cannot open for writing (" + reason(errno) + ")";
  const bool ok = write_all(fd, content.data(), content.size()) && sync_fd(fd);
  const int e = errno;
  if (::close(fd) != 0 && ok) return ": write failed (" + reason(errno) + ")";
  return ok ? "" : ": write failed (" + reason(e) + ")";
}

// Every temporary file first, then every rename; `shown`: the name errors give for a single file.
void write_all_or_nothing(const std::vector<std::pair<std::string, std::string>>& files, const std::string& shown) {
  std::vector<std::string> tmps;
  auto fail = [&](const std::string& target, const std::string& what) {
    for (const std::string& t : tmps) remove_temp(t);
    throw OutputError((shown.empty() ? target : shown) + what);
  };
  for (const auto& [target, content] : files) {
    tmps.push_back(make_temp_path(target));
    const std::string err = write_temp(tmps.back(), content);
    if (!err.empty()) fail(target, err);
  }
  // Refuse before replacing anything when a destination cannot be replaced by a file.
  for (const auto& [target, content] : files) {
    struct stat st;
    if (::stat(target.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) fail(target, ": cannot replace a directory");
  }
  for (size_t i = 0; i < files.size(); ++i)
    if (std::rename(tmps[i].c_str(), files[i].first.c_str()) != 0)
      fail(files[i].first, ": cannot rename the finished temporary file into place (" + reason(errno) + ")");
  for (const std::string& t : tmps) forget_temp(t);
}

}  // namespace

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs, bool overwrite) {
  for (const std::string& o : outputs) {
    if (o.empty() || o == "-") continue;
    for (const std::string& in : inputs)
      if (!in.empty() && in != "-" && same_file(o, in))
        throw UsageError(o + " is the input file" + (o == in ? "" : " " + in + " (the same file through another name)") +
                         "; refusing to overwrite it");
  }
  if (overwrite) return;
  for (const std::string& o : outputs) {
    struct stat st, target;
    if (o.empty() || o == "-" || ::lstat(o.c_str(), &st) != 0) continue;
    // A FIFO, a device or /dev/stdout is a stream written as it goes, not a file to replace.
    if (o.rfind("/dev/", 0) == 0 ||
        (::stat(o.c_str(), &target) == 0 && (S_ISFIFO(target.st_mode) || S_ISCHR(target.st_mode))))
      continue;
    throw UsageError(o + " exists; pass --overwrite to replace it");
  }
}

void check_output_folder(const std::string& target) {
  const std::string probe = make_temp_path(target);
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  const int e = errno;
  if (fd >= 0) ::close(fd);
  remove_temp(probe);
  if (fd < 0) throw OutputError(target + ": cannot create (" + reason(e) + ")");
}

void track_temp(const std::string& p) {
  if (p.size() >= kPathMax) throw OutputError(p + ": path too long");
  for (int i = 0; i < kSlots; ++i)
    if (!g_live[i]) {
      std::memcpy(g_path[i], p.c_str(), p.size() + 1);
      g_owner[i] = ::getpid();
      std::atomic_signal_fence(std::memory_order_seq_cst);
      g_live[i] = 1;
      return;
    }
  throw OutputError(p + ": too many temporary files open at once");
}

std::string make_temp_path(const std::string& target) {
  const size_t slash = target.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : target.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? target : target.substr(slash + 1);
  const size_t dot = name.find_last_of('.');
  const bool has_ext = dot != std::string::npos && dot > 0 && dot + 1 < name.size();
  const std::string stem = has_ext ? name.substr(0, dot) : name, ext = has_ext ? name.substr(dot) : "";
  const std::string p = dir + "." + stem + ".tmp-" + std::to_string(::getpid()) + "-" +
                        std::to_string(g_counter.fetch_add(1)) + ext;
  track_temp(p);
  return p;
}

void commit_temp(const std::string& tmp, const std::string& target) {
  // The data reaches the disk before the rename makes it the target: a crash then leaves the old
  // file or the new one, never an empty one.
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && sync_fd(fd);
  const int e = errno;
  if (fd >= 0) ::close(fd);
  if (!synced) {
    remove_temp(tmp);
    throw OutputError(target + ": write failed (" + reason(e) + ")");
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const int re = errno;
    remove_temp(tmp);
    throw OutputError(target + ": cannot rename the finished temporary file into place (" + reason(re) + ")");
  }
  forget_temp(tmp);
}

void remove_temp(const std::string& tmp) {
  ::unlink(tmp.c_str());
  forget_temp(tmp);
}

void remove_all_temps() {
  const pid_t self = ::getpid();
  for (int i = 0; i < kSlots; ++i)
    if (g_live[i] && g_owner[i] == self) {
      ::unlink(g_path[i]);
      g_live[i] = 0;
    }
}

void install_interrupt_cleanup() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
  write_all_or_nothing(files, "");
}

void write_file_atomically(const std::string& target, const std::string& content, const std::string& shown) {
  write_all_or_nothing({{target, content}}, shown);
}

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)), tmp_(make_temp_path(target_)) {
  const int fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0 || !(f_ = ::fdopen(fd, "wb"))) {
    const int e = errno;
    if (fd >= 0) ::close(fd);
    remove_temp(tmp_);
    throw OutputError(target_ + ": cannot create (" + reason(e) + ")");
  }
}

AtomicFile::~AtomicFile() { discard(); }

int AtomicFile::fd() const { return f_ ? ::fileno(f_) : -1; }

void AtomicFile::commit() {
  if (!f_) throw OutputError(target_ + ": write failed (already closed)");
  errno = 0;
  bool ok = std::fflush(f_) == 0 && !std::ferror(f_) && sync_fd(::fileno(f_));
  int e = errno;
  if (std::fclose(f_) != 0 && ok) ok = false, e = errno;
  f_ = nullptr;
  if (!ok) {
    remove_temp(tmp_);
    throw OutputError(target_ + ": write failed (" + reason(e ? e : EIO) + ")");
  }
  if (std::rename(tmp_.c_str(), target_.c_str()) != 0) {
    const int re = errno;
    remove_temp(tmp_);
    throw OutputError(target_ + ": cannot rename the finished temporary file into place (" + reason(re) + ")");
  }
  forget_temp(tmp_);
  tmp_.clear();
}

void AtomicFile::discard() {
  if (f_) std::fclose(f_);
  f_ = nullptr;
  if (!tmp_.empty()) remove_temp(tmp_);
  tmp_.clear();
}

}  // namespace rt_resample::cli
