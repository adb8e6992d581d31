// Meshing the connected components of a surface one by one, for surfaces whose components
// intersect only each other (assimp's spider: eyes set into the head; CGAL's blobby_3cc: three
// blobs through each other).
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "meshfix_vol/tetrahedralize.h"

namespace meshfix_vol {

// Whether (V, F), closed and outward oriented, can be meshed component by component: it has more
// than one component (faces joined through shared vertices), none of `pairs` (its intersecting
// face pairs, e.g. SelfIntersections::intersecting_pairs) lies within one component, and every
// component encloses a positive signed volume. Each component is then an embedded closed surface
// around a solid of winding number 1, and winding numbers add over components: the union of the
// components' tet meshes covers every point as often as (V, F) winds around it, with F as its
// boundary. That needs no flow at all, where one TetGen call cannot take the surface (its faces
// cross) and cMCF shrinks the small components to points (a singular system) or does not
// separate them. An inside-out component (a cavity inside another) keeps the whole surface
// together: it cancels winding only together with the component around it.
//
// When some components intersect themselves and the others do not (a character's body folds
// into itself, its eyes are set into it), `partly` says so: the self-intersecting components
// then go through the flows as one surface of their own, the others are meshed one by one.
struct ComponentsApart {
  bool apart = false;
  bool partly = false;     // several components, none inside out, some but not all with within pairs
  int components = 0;
  int cross_pairs = 0;     // pairs between two components
  int within_pairs = 0;    // pairs within one component (apart needs 0)
  int inside_out = 0;      // components of signed volume <= 0 (apart and partly need 0)
  std::vector<int> component_of_face;  // 0..components-1, in the order of their lowest face
  std::vector<char> self_intersecting;  // per component: it has a pair within itself
};
ComponentsApart components_apart(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                 const std::vector<std::pair<int, int>>& pairs);

// tetrahedralize() of every group of faces of (V, F) on its own (group[f] in 0..n-1, each group a
// closed intersection-free surface; faces of different groups share no vertex, else
// std::invalid_argument), merged: TV's first #V rows are V unchanged, then each group's interior
// Steiner points in group order; TT indexes TV, group by group. Throws TetGenError naming the
// group that TetGen refused.
void tetrahedralize_groups(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::vector<int>& group,
                           const TetrahedralizeOptions& options, Eigen::MatrixXd& TV, Eigen::MatrixXi& TT);
// tetrahedralize_groups with the connected components as groups.
void tetrahedralize_components(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                               const TetrahedralizeOptions& options, Eigen::MatrixXd& TV, Eigen::MatrixXi& TT);

}  // namespace meshfix_vol
