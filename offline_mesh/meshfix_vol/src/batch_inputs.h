// meshfix-vol --batch: the input files of a batch.
#pragma once

#include <string>
#include <vector>

namespace meshfix_vol {

// The mesh files directly in `dir` (not in subfolders): regular files (or links to them) whose
// extension, in any case, is one meshfix-vol reads (.obj .off .ply .stl), hidden files (".name",
// e.g. another run's temporary files) excluded, sorted by name (byte order). Throws
// std::runtime_error when `dir` is not a readable folder.
std::vector<std::string> batch_inputs(const std::string& dir);

}  // namespace meshfix_vol
