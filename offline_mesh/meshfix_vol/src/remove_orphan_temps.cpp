#include "remove_orphan_temps.h"

#include <filesystem>

namespace meshfix_vol {

int remove_orphan_temps(const std::string& dir, pid_t pid) {
  namespace fs = std::filesystem;
  const std::string tag = ".tmp-" + std::to_string(pid) + "-";
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(tag) != std::string::npos) {
      std::error_code rec;
      if (fs::remove(it->path(), rec)) ++removed;
    }
  }
  return removed;
}

}  // namespace meshfix_vol
