#include "spawn_self.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>

namespace meshfix_vol {

pid_t spawn_self(const std::vector<std::string>& args, int out_fd, long long memory_mb) {
  // Everything the child needs is prepared before fork: between fork and exec only
  // async-signal-safe calls are made.
  std::vector<std::string> all;
  all.reserve(args.size() + 1);
  all.push_back("meshfix-vol");
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot start a child process (") + std::strerror(errno) + ")");
  if (pid > 0) {
    ::setpgid(pid, pid);  // also here: a kill(-pid) right after the return must find the group
    return pid;
  }
  // The child.
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) _exit(127);  // the batch died before prctl
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = SIG_DFL;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::sigaction(sig, &sa, nullptr);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  const int null_fd = ::open("/dev/null", O_RDONLY);
  if (null_fd >= 0) ::dup2(null_fd, 0);
  ::dup2(out_fd, 1);
  ::dup2(out_fd, 2);
  if (memory_mb > 0) {
    struct rlimit rl;
    rl.rlim_cur = rl.rlim_max = static_cast<rlim_t>(memory_mb) << 20;
    ::setrlimit(RLIMIT_AS, &rl);
  }
  ::execv("/proc/self/exe", argv.data());
  const char* why = std::strerror(errno);
  const char head[] = "meshfix-vol --batch: cannot run /proc/self/exe: ";
  if (::write(2, head, sizeof head - 1) < 0 || ::write(2, why, std::strlen(why)) < 0 || ::write(2, "\n", 1) < 0) {
  }
  _exit(127);
}

}  // namespace meshfix_vol
