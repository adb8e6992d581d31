// Tetrahedral mesh files.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace meshfix_vol {

// Writes the tet mesh (TV, TT) with boundary triangles F in the format of path's extension:
// .mesh (Medit, ascii), .msh (Gmsh 2.2 ascii), .vtk (legacy VTK unstructured grid, ascii),
// .node or .ele (TetGen: writes <stem>.node, <stem>.ele and <stem>.face). Indices keep TV's
// order; tets keep their (positive) orientation, which all four formats share. Returns the
// paths written. Throws MeshIoError (mesh_io.h) on failure or an unknown extension.
std::vector<std::string> write_tet_mesh(const std::string& path, const Eigen::MatrixXd& TV,
                                        const Eigen::MatrixXi& TT, const Eigen::MatrixXi& F);

}  // namespace meshfix_vol
