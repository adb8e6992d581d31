#include "meshfix_vol/atomic_output.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

#include "meshfix_vol/mesh_io.h"

namespace meshfix_vol {
namespace {

// Fixed storage so that the signal handler touches no allocator: a slot is live when its flag is
// set, and its path is complete before the flag is.
constexpr int kSlots = 256;
constexpr size_t kPathMax = 4096;
char g_path[kSlots][kPathMax];
volatile std::sig_atomic_t g_live[kSlots];
std::atomic<unsigned> g_counter{0};

}  // namespace

void track_temp(const std::string& p) {
  if (p.size() >= kPathMax) throw MeshIoError(p + ": path too long");
  for (int i = 0; i < kSlots; ++i)
    if (!g_live[i]) {
      std::memcpy(g_path[i], p.c_str(), p.size() + 1);
      std::atomic_signal_fence(std::memory_order_seq_cst);
      g_live[i] = 1;
      return;
    }
  throw MeshIoError(p + ": too many temporary files open at once");
}

namespace {

void forget_temp(const std::string& p) {
  for (int i = 0; i < kSlots; ++i)
    if (g_live[i] && p == g_path[i]) g_live[i] = 0;
}

extern "C" void on_interrupt(int sig) {
  remove_all_temps();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

std::string make_temp_path(const std::string& target) {
  const size_t slash = target.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : target.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? target : target.substr(slash + 1);
  const std::string ext = file_extension(name);
  const std::string stem = ext.empty() ? name : name.substr(0, name.size() - ext.size() - 1);
  const std::string p = dir + "." + stem + ".tmp-" + std::to_string(::getpid()) + "-" +
                        std::to_string(g_counter.fetch_add(1)) + (ext.empty() ? "" : "." + ext);
  track_temp(p);
  return p;
}

void commit_temp(const std::string& tmp, const std::string& target) {
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    remove_temp(tmp);
    throw MeshIoError(target + ": cannot rename the finished temporary file into place (" + why + ")");
  }
  forget_temp(tmp);
}

void remove_temp(const std::string& tmp) {
  ::unlink(tmp.c_str());
  forget_temp(tmp);
}

void remove_all_temps() {
  for (int i = 0; i < kSlots; ++i)
    if (g_live[i]) {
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

void write_file_atomically(const std::string& target_path, const std::string& content, const std::string& shown) {
  const std::string& target = shown.empty() ? target_path : shown;
  const std::string tmp = make_temp_path(target_path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const std::string why = std::strerror(errno);
    forget_temp(tmp);
    throw MeshIoError(target + ": cannot open for writing (" + why + ")");
  }
  const char* p = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const std::string why = w < 0 ? std::strerror(errno) : "short write";
      ::close(fd);
      remove_temp(tmp);
      throw MeshIoError(target + ": write failed (" + why + ")");
    }
    p += w;
    left -= static_cast<size_t>(w);
  }
  if (::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    remove_temp(tmp);
    throw MeshIoError(target + ": write failed (" + why + ")");
  }
  commit_temp(tmp, target_path);
}

}  // namespace meshfix_vol
