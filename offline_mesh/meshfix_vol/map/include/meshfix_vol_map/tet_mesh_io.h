// Tetrahedral mesh files: readers used by the independent validator and writers used by the tests
// and the application examples. Formats (chosen by the extension of `path`):
//   .mesh  Medit ASCII (MeshVersionFormatted 1|2, Vertices, Tetrahedra; other sections skipped)
//   .msh   Gmsh ASCII 2.2 or 4.1 (nodes in file order, element type 4 = tetrahedron)
//   .vtk   legacy VTK ASCII UNSTRUCTURED_GRID (classic CELLS or 5.x OFFSETS/CONNECTIVITY;
//          cell type 10 = tetrahedron, other cell types are ignored)
//   .node  TetGen .node + .ele beside it (either name may be given; 0- or 1-based)
// Vertex i of the result is the i-th vertex listed in the file; tets are 0-based, in file order,
// with their vertex order unchanged. Writers print coordinates with 17 significant digits so
// that reading them back gives bit-identical doubles.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace meshfix_vol_map {

// Default element limit of the readers (meshfix-check --max-elements): the same as meshfix-vol's
// (meshfix_vol::kDefaultMaxElements, static_assert in run_check.cpp).
constexpr long long kDefaultMaxElements = 50'000'000;

// Reads TV (#V x 3) and T (#T x 4) from `path`. Returns false and sets `error` (a sentence naming
// the file and the line or item) when the file is missing, of an unknown extension, truncated or
// malformed; an index out of range is reported by the validator, not here, unless it is negative.
// Every count a file declares (vertices, tets, cells, elements, items of a skipped section) is
// checked against max_elements (clamped to 1..2^31-1) and against the tokens left in the file
// before anything is allocated.
bool read_tet_mesh(const std::string& path, Eigen::MatrixXd& TV, Eigen::MatrixXi& T,
                   std::string& error, long long max_elements = kDefaultMaxElements);

// read_tet_mesh on a file already in memory (read_tet_mesh calls these; so do the fuzz targets):
// `name`'s extension gives the format (.mesh, .msh, .vtk) and `name` prefixes the messages.
bool read_tet_mesh_text(const std::string& name, const std::string& text, Eigen::MatrixXd& TV,
                        Eigen::MatrixXi& T, std::string& error,
                        long long max_elements = kDefaultMaxElements);
// TetGen's pair: the .node and the .ele text, each with the name its messages give.
bool read_tetgen_text(const std::string& node_name, const std::string& node_text,
                      const std::string& ele_name, const std::string& ele_text, Eigen::MatrixXd& TV,
                      Eigen::MatrixXi& T, std::string& error,
                      long long max_elements = kDefaultMaxElements);

// Point fields for the VTK writer: name -> one value per vertex.
using PointFields = std::map<std::string, Eigen::VectorXd>;

// Writes TV, T to `path` in the format of its extension (.mesh, .msh (4.1), .vtk, .node (+.ele)).
// `fields` are written only by the .vtk writer (POINT_DATA scalars). Returns false and sets
// `error` when the file cannot be written.
bool write_tet_mesh(const std::string& path, const Eigen::MatrixXd& TV, const Eigen::MatrixXi& T,
                    std::string& error, const PointFields& fields = {});

}  // namespace meshfix_vol_map
