// meshfix-vol --batch: the temporary files a killed child left.
#pragma once

#include <sys/types.h>

#include <string>

namespace meshfix_vol {

// Removes the temporary files process `pid` left in `dir`: the names make_temp_path() gives,
// ".STEM.tmp-PID-N[.EXT]". A child removes its own on SIGINT/SIGTERM/SIGHUP and on errors; this
// is for one that could not (SIGKILL, an out-of-memory kill, a crash). Returns how many it removed.
int remove_orphan_temps(const std::string& dir, pid_t pid);

}  // namespace meshfix_vol
