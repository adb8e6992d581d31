// Constrained Delaunay tetrahedralization of an intersection-free closed surface (TetGen library).
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace meshfix_vol {

struct TetGenError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct TetrahedralizeOptions {
  double radius_edge = 2.0;  // TetGen -q: bound on circumradius / shortest edge (thesis: ~2)
  double max_volume = 0;     // TetGen -a: 0 = no volume bound
};

// TV: #TV x 3, TT: #TT x 4. Runs TetGen with -pY (piecewise linear complex, no Steiner point on
// the boundary: every face of F is a face of exactly one tet) and -q (quality, interior Steiner
// points only). Guarantees checked before returning, TetGenError otherwise: TV's first #V rows are
// V unchanged, every tet is positive (det[b-a, c-a, d-a] > 0, exact predicate), every face of F
// bounds exactly one tet. TetGen runs in a forked worker process (POSIX) so that a TetGen crash
// becomes a TetGenError instead of taking the caller down.
void tetrahedralize(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const TetrahedralizeOptions& options,
                    Eigen::MatrixXd& TV, Eigen::MatrixXi& TT);

// Shortest edge of F over the bounding box diagonal of V (0 for an empty mesh). TetGen works to a
// relative tolerance of 1e-8 of the bounding box (its -T default): below kMinEdgeExtentRatio it
// merges, drops or crashes (SEGV in its memory pool on a vertex at 1e9 beside unit edges). The
// ratio does not change under scaling, so rescaling the input cannot help: such surfaces are
// rejected, by check_input and again before TetGen, with this reason.
constexpr double kMinEdgeExtentRatio = 1e-8;
double edge_extent_ratio(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double* shortest = nullptr,
                         double* diagonal = nullptr);
// "" when the ratio is acceptable, otherwise the reason (names the values and the limit).
std::string edge_extent_problem(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// Requirement checks of thesis §5.4 on a tet mesh whose boundary should be F (vertex ids shared).
struct TetMeshCheck {
  int non_positive = 0;           // tets with det <= 0 (exact)
  int missing_boundary_faces = 0; // faces of F that are not a face of exactly one tet
  int overshared_faces = 0;       // tet faces shared by more than two tets
  int extra_boundary_faces = 0;   // tet faces on one tet only that are not in F
  bool ok() const {
    return non_positive == 0 && missing_boundary_faces == 0 && overshared_faces == 0 && extra_boundary_faces == 0;
  }
};
TetMeshCheck check_tet_mesh(const Eigen::MatrixXd& TV, const Eigen::MatrixXi& TT, const Eigen::MatrixXi& F);

}  // namespace meshfix_vol
