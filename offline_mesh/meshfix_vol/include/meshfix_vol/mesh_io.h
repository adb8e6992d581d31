// Triangle mesh files: OBJ, OFF, PLY (ascii, binary little/big endian), STL (ascii, binary).
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace meshfix_vol {

// Thrown for unreadable, malformed or unsupported files; what() names the file and the problem.
struct MeshIoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads a triangle mesh; the format comes from the extension (.obj .off .ply .stl, any case).
// V: #V x 3 positions in file order. F: #F x 3 zero-based vertex indices; polygons with more
// than three corners are triangulated by triangulate_polygon (a fan when convex, ear clipping
// when concave; vertices are never added or reordered). STL stores no connectivity: corners
// with bit-identical coordinates become one vertex, in first-seen order.
// max_elements bounds the vertices and the triangles (after triangulation), and every count a
// header declares (OFF, PLY, binary STL); declared counts are also checked against the file size
// before anything is allocated. Either failure is a MeshIoError naming the count and the limit.
constexpr long long kDefaultMaxElements = 50'000'000;
constexpr long long kMaxElementsCap = 2'000'000'000;  // indices are int
void read_mesh(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F,
               long long max_elements = kDefaultMaxElements);

// read_mesh on a file already in memory (read_mesh reads the file and calls this; the fuzz
// targets call it directly): `bytes` is the whole file, `name` gives the format by its extension
// and prefixes every message, as the path does for read_mesh.
void read_mesh_data(const std::string& name, const std::string& bytes, Eigen::MatrixXd& V,
                    Eigen::MatrixXi& F, long long max_elements = kDefaultMaxElements);

// Writes a triangle mesh in the format of the extension. binary selects binary PLY (little
// endian) or binary STL; OBJ and OFF are always text. Coordinates are written round-trip exact.
void write_mesh(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                bool binary = false);

// Lower-case extension without the dot ("" when there is none).
std::string file_extension(const std::string& path);

}  // namespace meshfix_vol
