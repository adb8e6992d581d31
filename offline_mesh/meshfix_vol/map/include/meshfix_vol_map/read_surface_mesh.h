// Reads a triangle surface for the validator, independently of meshfix-vol's own readers.
// Formats by extension: .obj (v / f, negative indices, "a/b/c" corners), .off, .ply (ASCII and
// binary little/big endian; vertex x, y, z of any scalar type, face list "vertex_indices" or
// "vertex_index"), .stl (ASCII or binary; corners with bit-identical coordinates are welded into
// one vertex, numbered in order of first appearance). Polygons with more than three corners are
// split as a fan (c0, ci, ci+1), the way meshfix-vol's input check documents it.
#pragma once

#include <Eigen/Core>
#include <string>

namespace meshfix_vol_map {

// V: #V x 3 vertex positions (bit-exact as parsed by strtod / read from binary), F: #F x 3
// 0-based corner indices. Returns false and sets `error` on a missing, malformed or empty file.
bool read_surface_mesh(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F,
                       std::string& error);

}  // namespace meshfix_vol_map
