// Vertices whose own faces overlap each other ("crumpled" vertices), a local obstruction to Ω.
//
// Why (issue #16, measured on CGAL's cow): near a surface vertex v, a locally injective volume map
// fills the inner side of v's umbrella with positive tets that all meet at v, so the umbrella's
// link (the ring of its faces seen from v: a closed polygon on the unit sphere around v, one arc
// per face) must bound the disk those tets cover. When two arcs of the link cross, two faces at v
// overlap along a ray from v and the link is no simple polygon; a polygon with one crossing
// bounds no immersed disk, so no map with v as it is exists, whatever Ω does with the interior
// (the cow's vertices 956 and 2384: the winding numbers there are all >= 0, so the check accepts
// them, and Ω's attraction phase stalls 0.2 mean edges short of them). The reverse flow untangles
// such a vertex in U_0, and Ω would have to crumple it back.
//
// Input: V (#V x 3), F (#F x 3). Output: the vertices (sorted) whose faces form one closed fan
// (a manifold vertex) whose link has two non-adjacent arcs that cross.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace meshfix_vol {

std::vector<int> crumpled_vertices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// The same for the listed vertices only, with vertex_faces[v] the faces using v (for a caller
// testing a few vertices many times: smooth_flaps, once per smoothing increment).
std::vector<int> crumpled_vertices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                   const std::vector<std::vector<int>>& vertex_faces,
                                   const std::vector<int>& vertices);

}  // namespace meshfix_vol
