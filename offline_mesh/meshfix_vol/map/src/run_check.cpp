#include "meshfix_vol_map/run_check.h"

#include <cstring>

#include "meshfix_vol/mesh_io.h"  // the limits of meshfix-vol's --max-elements
#include "meshfix_vol_map/check_volume_mesh.h"
#include "meshfix_vol_map/read_surface_mesh.h"
#include "meshfix_vol_map/tet_mesh_io.h"
#include "rt_resample/cli.h"
#include "text_tokens.h"

namespace meshfix_vol_map {

// One default for both tools' --max-elements (this library keeps its own readers).
static_assert(kDefaultMaxElements == meshfix_vol::kDefaultMaxElements);

namespace {
// JSON string contents: quotes and backslashes escaped, control characters dropped, invalid
// UTF-8 (raw bytes of a bad file in the error message) replaced by U+FFFD.
std::string escape(const std::string& s) {
  std::string o;
  for (char c : detail::to_valid_utf8(s)) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) o += c;
  }
  return o;
}
}  // namespace

int run_check(const std::string& mesh_path, const std::string& input_path, FILE* out, FILE* err,
              long long max_elements) {
  Eigen::MatrixXd TV, V0;
  Eigen::MatrixXi T, F;
  std::string error;
  const bool mesh_ok = read_tet_mesh(mesh_path, TV, T, error, max_elements);
  if (mesh_ok) read_surface_mesh(input_path, V0, F, error, max_elements);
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
  // How far the boundary is from IN: e.g. a mesh of a --repair'ed surface checked against the
  // original input.
  if (c.boundary_vertex_mismatches > 0)
    std::fprintf(err, "meshfix-vol --check: %lld of %lld input vertices are not at their input position; "
                 "max boundary deviation %.6g (bbox diagonal of the input %.6g)\n",
                 c.boundary_vertex_mismatches, c.num_input_vertices, c.max_boundary_deviation,
                 V0.rows() ? (V0.colwise().maxCoeff() - V0.colwise().minCoeff()).norm() : 0.0);
  return 1;
}

int check_main(int argc, const char* const* argv) {
  // Also `meshfix-vol --check OUT --against IN`: messages name the command that ran.
  const std::string argv0 = argc > 0 ? argv[0] : "";
  const bool via_meshfix_vol = argv0.size() >= 11 && argv0.compare(argv0.size() - 11, 11, "meshfix-vol") == 0;
  std::string mesh, input;
  long long max_elements = kDefaultMaxElements;
  rt_resample::cli::Parser p(
      via_meshfix_vol ? "meshfix-vol --check" : "meshfix-check",
      via_meshfix_vol ? "meshfix-vol --check OUT --against IN" : "meshfix-check OUT --against IN",
      "Independent validator of a tetrahedral mesh inside a self-intersecting surface.\n"
      "Checks: boundary vertices 0..n-1 bit-identical to IN's, every input triangle a boundary face\n"
      "and no other boundary face, every tet positive (exact orientation), combinatorial 3-manifold.\n"
      "Prints a JSON verdict on stdout.");
  auto set_mesh = [&](const std::string& v) {
    if (!mesh.empty()) throw rt_resample::cli::UsageError("unexpected argument '" + v + "' (OUT is '" + mesh + "')");
    mesh = v;
  };
  p.positional(
       "OUT",
       "tet mesh: .mesh (Medit), .msh (Gmsh 2.2/4.1 ASCII), .vtk (legacy ASCII), .node (+.ele)",
       set_mesh)
      .text("--against", "IN", "the input surface: .obj, .off, .ply, .stl", &input)
      .text("--check", "OUT", "the tet mesh (instead of the positional OUT)", set_mesh)
      .integer("--max-elements", "N",
               "largest number of vertices, tets or triangles OUT or IN may have or declare "
               "(header counts "
               "are also checked against the file size before anything is read)",
               &max_elements, 1, meshfix_vol::kMaxElementsCap)
      .epilog("Exit status: 0 valid, 1 invalid, 2 unreadable or bad usage.");
  if (auto rc = p.parse(argc, argv)) return *rc;
  if (mesh.empty() || input.empty()) return p.usage_error("need OUT and --against IN");
  return run_check(mesh, input, stdout, stderr, max_elements);
}

}  // namespace meshfix_vol_map
