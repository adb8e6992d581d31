// Independent validator of a tetrahedral mesh inside a (possibly self-intersecting) surface,
// thesis §5.4 requirements restated as checks. It shares no code with the mesh-building stages
// (its reader takes only the rule that turns an input polygon into triangles, triangulate_polygon.h,
// which defines the input triangles the output must have as boundary).
//
// Inputs: the output mesh TV (#TV x 3), T (#T x 4) and the input surface V0 (#V0 x 3), F (#F x 3,
// outward oriented). Requirements checked:
//   1. boundary: TV has at least #V0 rows and rows 0..#V0-1 are bit-identical to V0;
//   2. faces: every input triangle is a boundary face (a face of exactly one tet), with the tet's
//      outward orientation, and there is no other boundary face;
//   3. orientation: every tet is positive, det[b-a, c-a, d-a] > 0, decided exactly (CGAL);
//   4. manifold: every face is shared by at most two tets that induce opposite orientations on it,
//      every vertex is used, and every vertex star is face-connected with a link that is a sphere
//      (interior vertex) or a disk (vertex on the boundary), counted by its Euler characteristic.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace meshfix_vol_map {

struct VolumeMeshCheck {
  bool valid = false;
  // sizes
  long long num_vertices = 0, num_tets = 0, num_input_vertices = 0, num_input_faces = 0;
  // 0. indices
  long long bad_index_tets = 0;  // index out of range or repeated in one tet
  // 1. boundary positions
  long long boundary_vertex_mismatches = 0;  // not bit-identical (or missing rows)
  double max_boundary_deviation = 0;         // max |TV_i - V0_i| (Euclidean) over i < #V0
  long long non_finite_vertices = 0;
  // 2. boundary faces
  long long missing_boundary_faces = 0;   // input triangle not a boundary face
  long long reversed_boundary_faces = 0;  // a boundary face, but oriented against the input
  long long extra_boundary_faces = 0;     // boundary face that is no input triangle
  long long duplicate_input_faces = 0;
  // 3. orientation (exact)
  long long negative_tets = 0, degenerate_tets = 0;  // #inverted = negative + degenerate
  // 4. combinatorial manifold
  long long overshared_faces = 0;          // face of more than two tets
  long long inconsistent_faces = 0;        // two tets inducing the same orientation on a face
  long long non_manifold_vertices = 0;     // star not face-connected or link neither sphere nor disk
  long long unused_vertices = 0;
  // quality (informative, double precision)
  double min_dihedral_deg = 0, max_dihedral_deg = 0;
  double min_volume = 0, total_volume = 0;
  std::vector<std::string> errors;  // up to a few examples per failed requirement

  long long inverted() const { return negative_tets + degenerate_tets; }
};

// Runs every check (never stops at the first failure, so the verdict lists them all).
VolumeMeshCheck check_volume_mesh(const Eigen::MatrixXd& TV, const Eigen::MatrixXi& T,
                                  const Eigen::MatrixXd& V0, const Eigen::MatrixXi& F);

// The verdict as one JSON object (keys as the struct's fields, "valid" first).
std::string volume_mesh_check_json(const VolumeMeshCheck& c, const std::string& mesh_path = "",
                                   const std::string& input_path = "");

}  // namespace meshfix_vol_map
