// meshfix-vol --batch: one input file runs in a child process of the same binary.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace meshfix_vol {

// Starts this executable again (/proc/self/exe, argv[0] "meshfix-vol") with `args`: no shell, the
// arguments reach it as they are. The child reads /dev/null, writes stdout and stderr to `out_fd`,
// runs in a process group of its own (so that kill(-pid, sig) also reaches the TetGen worker it
// forks, and a terminal's Ctrl-C reaches only the batch, which stops the children itself), gets
// SIGTERM if the batch dies (PR_SET_PDEATHSIG), and, with `memory_mb` > 0, an address-space
// limit (RLIMIT_AS) so that an out-of-memory input fails alone. Returns the child's pid; throws
// std::runtime_error when fork fails. An exec failure shows as exit status 127 with the reason
// on out_fd.
pid_t spawn_self(const std::vector<std::string>& args, int out_fd, long long memory_mb = 0);

}  // namespace meshfix_vol
