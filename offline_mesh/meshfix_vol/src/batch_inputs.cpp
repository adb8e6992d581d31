#include "batch_inputs.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "meshfix_vol/mesh_io.h"

namespace meshfix_vol {

std::vector<std::string> batch_inputs(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error(dir + ": not a folder");
  std::vector<std::string> names;
  fs::directory_iterator it(dir, ec), end;
  if (ec) throw std::runtime_error(dir + ": cannot list the folder (" + ec.message() + ")");
  for (; it != end; it.increment(ec)) {
    if (ec) throw std::runtime_error(dir + ": cannot list the folder (" + ec.message() + ")");
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    const std::string ext = file_extension(name);
    if (ext != "obj" && ext != "off" && ext != "ply" && ext != "stl") continue;
    std::error_code fec;
    if (!fs::is_regular_file(it->path(), fec)) continue;  // follows links; folders, FIFOs, devices skipped
    names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace meshfix_vol
