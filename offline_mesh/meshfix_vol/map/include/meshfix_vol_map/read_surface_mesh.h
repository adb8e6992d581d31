// Reads a triangle surface for the validator, independently of meshfix-vol's own readers.
// Formats by extension: .obj (v / f, negative indices, "a/b/c" corners), .off, .ply (ASCII and
// binary little/big endian; vertex x, y, z of any scalar type, face list "vertex_indices" or
// "vertex_index"), .stl (ASCII or binary; corners with bit-identical coordinates are welded into
// one vertex, numbered in order of first appearance). Polygons with more than three corners are
// split as a fan (c0, ci, ci+1), the way meshfix-vol's input check documents it.
#pragma once

#include <Eigen/Core>
#include <string>

#include "meshfix_vol_map/tet_mesh_io.h"  // kDefaultMaxElements

namespace meshfix_vol_map {

// V: #V x 3 vertex positions (bit-exact as parsed by strtod / read from binary), F: #F x 3
// 0-based corner indices. Returns false and sets `error` on a missing, malformed or empty file.
// max_elements (clamped to 1..2^31-1) bounds the vertices, the triangles (after the fan split) and
// every count a header declares (OFF counts, binary STL's, PLY elements with properties); declared
// counts are also checked against the file size before anything is allocated.
bool read_surface_mesh(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F,
                       std::string& error, long long max_elements = kDefaultMaxElements);

// read_surface_mesh on a file already in memory (read_surface_mesh calls it; so do the fuzz
// targets): `name`'s extension gives the format and `name` prefixes the messages.
bool read_surface_mesh_text(const std::string& name, const std::string& text, Eigen::MatrixXd& V,
                            Eigen::MatrixXi& F, std::string& error,
                            long long max_elements = kDefaultMaxElements);

}  // namespace meshfix_vol_map
