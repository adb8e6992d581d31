// Closing small holes of an open triangle mesh (CGAL Polygon Mesh Processing).
#pragma once

#include <Eigen/Core>

#include "meshfix_vol/repair_step_report.h"

namespace meshfix_vol {

// Fills every boundary loop of at most max_hole_edges edges with CGAL's
// triangulate_refine_and_fair_hole (a minimal-area triangulation, refined to the density around
// it, then faired); the input's vertices and faces keep their indices, new ones are appended.
// A loop that passes a vertex twice (two holes touching at a corner) and that CGAL cannot fill
// is cut there into simple loops, each closed by its triangle (3 edges) or a fan from a new
// vertex at its centroid (unrefined: the halfedge mesh cannot re-link its border there). Throws InvalidInput when a loop is larger
// (naming its size, a vertex on it and its extent), when CGAL finds no triangulation of a simple
// loop that adds no edge already in the mesh, or when the faces are not an oriented 2-manifold
// (CGAL cannot build the mesh: the message names the edge or vertex). No hole: FV == V, FF == F.
RepairStepReport fill_holes(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int max_hole_edges,
                            Eigen::MatrixXd& FV, Eigen::MatrixXi& FF);

}  // namespace meshfix_vol
