// --repair's vertex splitting: a vertex where separate fans of faces touch (a "bowtie": two
// solids or two parts of one touching at a single point) becomes one vertex per fan, at the same
// position. Nothing moves; the surface keeps its point set.
#pragma once

#include <Eigen/Core>

#include "meshfix_vol/repair_step_report.h"

namespace meshfix_vol {

// Fans: the faces around a vertex joined through its edges that have exactly two faces (F, as the
// repair hands it on, has no face repeating a vertex; such a face would join no fan). At each
// vertex with more than one fan, the fans after the first (the one with the lowest face) get a
// copy of the vertex each, appended to RV in the order of the vertices and fans; with
// closed_fans_only, only fans without a border edge at the vertex are split off (open fans
// stay on the vertex, for the hole filling to join: CGAL's halfedge mesh can take a vertex with
// several border gaps, not one with a closed fan and anything else). A split fan that is the
// first at its vertex keeps it. Face order is kept; with nothing to split RV == V, RF == F.
// count: vertices split; vertices_added: copies.
RepairStepReport split_nonmanifold_vertices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, bool closed_fans_only,
                                            Eigen::MatrixXd& RV, Eigen::MatrixXi& RF);

}  // namespace meshfix_vol
