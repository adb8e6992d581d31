// Triangles of one polygonal face of a mesh file (OFF, OBJ and PLY allow faces of any corner
// count), shared by meshfix-vol's readers and the validator's (`--check`), so that both see the
// same input triangles.
#pragma once

#include <cstddef>
#include <vector>

namespace meshfix_vol {

// Appends the triangles of the face `poly` (indices into the n points xyz[3i .. 3i + 2]) to `out`
// as index triples, each oriented as the face. A convex face (in the plane of its Newell normal
// no corner turns against the others), a triangle, a face with a corner out of [0, n) (the reader
// rejects it afterwards) and one without area are fan-triangulated from their first corner, as
// readers usually do (so every convex face gives the triangles it always gave). A concave face is
// ear-clipped instead: a fan from a corner can leave the face (CGAL's corner_poly: L-shaped
// hexagons, whose fans made 12 intersecting pairs and overlapping triangles): repeatedly the
// first corner, in the face's order, that turns with the face and whose triangle with its two
// neighbours holds no other remaining corner is cut off (fans what is left if no corner is such
// an ear: a face that crosses itself). Faces of more than kMaxEarClipCorners corners are fanned.
constexpr size_t kMaxEarClipCorners = 256;
void triangulate_polygon(const double* xyz, long long n, const std::vector<long long>& poly,
                         std::vector<long long>& out);

}  // namespace meshfix_vol
