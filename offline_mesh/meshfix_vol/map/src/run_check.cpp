#include "meshfix_vol_map/run_check.h"

#include <cstring>

#include "meshfix_vol_map/check_volume_mesh.h"
#include "meshfix_vol_map/read_surface_mesh.h"
#include "meshfix_vol_map/tet_mesh_io.h"

namespace meshfix_vol_map {

namespace {
std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) o += c;
  }
  return o;
}
}  // namespace

int run_check(const std::string& mesh_path, const std::string& input_path, FILE* out, FILE* err) {
  Eigen::MatrixXd TV, V0;
  Eigen::MatrixXi T, F;
  std::string error;
  const bool mesh_ok = read_tet_mesh(mesh_path, TV, T, error);
  if (mesh_ok) read_surface_mesh(input_path, V0, F, error);
  if (!error.empty()) {
    std::fprintf(out, "{\n  \"valid\": false,\n  \"readable\": false,\n  \"mesh\": \"%s\",\n"
                 "  \"input\": \"%s\",\n  \"error\": \"%s\"\n}\n",
                 escape(mesh_path).c_str(), escape(input_path).c_str(), escape(error).c_str());
    std::fprintf(err, "meshfix-vol --check: unreadable: %s\n", error.c_str());
    return 2;
  }
  const VolumeMeshCheck c = check_volume_mesh(TV, T, V0, F);
  std::fputs(volume_mesh_check_json(c, mesh_path, input_path).c_str(), out);
  if (c.valid) {
    std::fprintf(err, "meshfix-vol --check: VALID: %lld tets, %lld vertices, min dihedral %.2f deg\n",
                 c.num_tets, c.num_vertices, c.min_dihedral_deg);
    return 0;
  }
  std::fprintf(err, "meshfix-vol --check: INVALID: %s%s\n",
               c.errors.empty() ? "see the JSON verdict" : c.errors.front().c_str(),
               c.errors.size() > 1 ? " (and more, see the JSON verdict)" : "");
  return 1;
}

int check_main(int argc, const char* const* argv) {
  static const char kUsage[] =
      "usage: meshfix-check OUT --against IN\n"
      "\n"
      "Independent validator of a tetrahedral mesh inside a self-intersecting surface.\n"
      "  OUT  tet mesh: .mesh (Medit), .msh (Gmsh 2.2/4.1 ASCII), .vtk (legacy ASCII), .node (+.ele)\n"
      "  IN   the input surface: .obj, .off, .ply, .stl\n"
      "Checks: boundary vertices 0..n-1 bit-identical to IN's, every input triangle a boundary face\n"
      "and no other boundary face, every tet positive (exact orientation), combinatorial 3-manifold.\n"
      "Prints a JSON verdict on stdout. Exit status: 0 valid, 1 invalid, 2 unreadable or bad usage.\n";
  std::string mesh, input;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (!std::strcmp(a, "-h") || !std::strcmp(a, "--help")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (!std::strcmp(a, "--against") || !std::strcmp(a, "--check")) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "meshfix-check: %s needs a file name\n%s", a, kUsage);
        return 2;
      }
      (a[2] == 'a' ? input : mesh) = argv[++i];
    } else if (a[0] == '-' && a[1]) {
      std::fprintf(stderr, "meshfix-check: unknown option %s\n%s", a, kUsage);
      return 2;
    } else if (mesh.empty()) {
      mesh = a;
    } else {
      std::fprintf(stderr, "meshfix-check: unexpected argument %s\n%s", a, kUsage);
      return 2;
    }
  }
  if (mesh.empty() || input.empty()) {
    std::fprintf(stderr, "meshfix-check: need OUT and --against IN\n%s", kUsage);
    return 2;
  }
  return run_check(mesh, input, stdout, stderr);
}

}  // namespace meshfix_vol_map
