// `meshfix-vol --check OUT --against IN` (and the standalone `meshfix-check OUT --against IN`):
// reads the tet mesh OUT (.mesh/.msh/.vtk/.node) and the input surface IN (.obj/.off/.ply/.stl)
// with this library's own readers, runs check_volume_mesh and prints the JSON verdict to `out`.
#pragma once

#include <cstdio>
#include <string>

#include "meshfix_vol_map/tet_mesh_io.h"  // kDefaultMaxElements

namespace meshfix_vol_map {

// Exit status: 0 valid, 1 invalid, 2 unreadable (the JSON then has "valid": false and "error").
// A one-line summary goes to `err` (stderr in the tools). max_elements bounds every count both
// files have or declare (read_tet_mesh, read_surface_mesh; --max-elements).
int run_check(const std::string& mesh_path, const std::string& input_path, FILE* out, FILE* err,
              long long max_elements = kDefaultMaxElements);

// Command line front end: accepts "OUT --against IN" (also with a leading "--check").
// -h/--help prints usage and returns 0; bad usage prints a message and returns 2.
int check_main(int argc, const char* const* argv);

}  // namespace meshfix_vol_map
