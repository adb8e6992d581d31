// --repair's face-orientation step: faces written with inconsistent windings (a polygon soup
// "shuffled" face by face, OBJ/STL exporters that flip some faces) are flipped to agree with
// their neighbours, before hole filling, which needs a consistently oriented surface.
#pragma once

#include <Eigen/Core>

#include "meshfix_vol/repair_step_report.h"

namespace meshfix_vol {

// Flips faces of F so that every edge with exactly two faces is traversed by them in opposite
// directions. Faces are joined into patches through such edges (edges with one face, a
// boundary, or more than two, non-manifold, do not join); in each patch the smaller of the two
// consistent orientations' sets of faces to flip is flipped (ties: the patch's lowest face keeps
// its winding). The side a patch then faces is left to the orientation step
// (reorient_components.h), which needs the surface closed. A face (a, b, c) becomes (a, c, b);
// vertices and face order do not change, so with nothing to flip RF == F.
// count: patches with flipped faces; faces_flipped: their faces.
// Throws InvalidInput when a patch has no consistent orientation (a Möbius band or a Klein
// bottle: one-sided, it bounds no solid), naming an edge where the orientations meet.
RepairStepReport orient_faces(const Eigen::MatrixXi& F, Eigen::MatrixXi& RF);

}  // namespace meshfix_vol
