#include <Eigen/Dense>
#include "meshfix_vol/write_tet_mesh.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "rt_resample/atomic_output.h"
#include "meshfix_vol/mesh_io.h"

namespace meshfix_vol {
namespace {
// Through a temporary file beside `path` and a rename: never a partial file
// (rt_resample/atomic_output.h).
void save(const std::string& path, const std::string& text) { rt_resample::cli::write_file_atomically(path, text); }
std::string xyz(const Eigen::MatrixXd& V, Eigen::Index i) {
  char b[96];
  std::snprintf(b, sizeof b, "%.17g %.17g %.17g", V(i, 0), V(i, 1), V(i, 2));
  return b;
}
}  // namespace

std::vector<std::string> write_tet_mesh(const std::string& path, const Eigen::MatrixXd& TV,
                                        const Eigen::MatrixXi& TT, const Eigen::MatrixXi& F) {
  const std::string ext = file_extension(path);
  std::ostringstream s;
  if (ext == "mesh") {
    s << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << TV.rows() << "\n";
    for (Eigen::Index i = 0; i < TV.rows(); ++i) s << xyz(TV, i) << " 0\n";
    s << "Triangles\n" << F.rows() << "\n";
    for (Eigen::Index f = 0; f < F.rows(); ++f) s << F(f, 0) + 1 << " " << F(f, 1) + 1 << " " << F(f, 2) + 1 << " 1\n";
    s << "Tetrahedra\n" << TT.rows() << "\n";
    for (Eigen::Index t = 0; t < TT.rows(); ++t)
      s << TT(t, 0) + 1 << " " << TT(t, 1) + 1 << " " << TT(t, 2) + 1 << " " << TT(t, 3) + 1 << " 1\n";
    s << "End\n";
    save(path, s.str());
    return {path};
  }
  if (ext == "msh") {
    s << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << TV.rows() << "\n";
    for (Eigen::Index i = 0; i < TV.rows(); ++i) s << i + 1 << " " << xyz(TV, i) << "\n";
    s << "$EndNodes\n$Elements\n" << F.rows() + TT.rows() << "\n";
    long long id = 1;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      s << id++ << " 2 2 1 1 " << F(f, 0) + 1 << " " << F(f, 1) + 1 << " " << F(f, 2) + 1 << "\n";
    for (Eigen::Index t = 0; t < TT.rows(); ++t)
      s << id++ << " 4 2 2 1 " << TT(t, 0) + 1 << " " << TT(t, 1) + 1 << " " << TT(t, 2) + 1 << " " << TT(t, 3) + 1 << "\n";
    s << "$EndElements\n";
    save(path, s.str());
    return {path};
  }
  if (ext == "vtk") {
    s << "# vtk DataFile Version 3.0\nmeshfix-vol tetrahedral mesh\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS "
      << TV.rows() << " double\n";
    for (Eigen::Index i = 0; i < TV.rows(); ++i) s << xyz(TV, i) << "\n";
    s << "CELLS " << TT.rows() << " " << 5 * TT.rows() << "\n";
    for (Eigen::Index t = 0; t < TT.rows(); ++t)
      s << "4 " << TT(t, 0) << " " << TT(t, 1) << " " << TT(t, 2) << " " << TT(t, 3) << "\n";
    s << "CELL_TYPES " << TT.rows() << "\n";
    for (Eigen::Index t = 0; t < TT.rows(); ++t) s << "10\n";
    save(path, s.str());
    return {path};
  }
  if (ext == "node" || ext == "ele") {
    const std::string stem = path.substr(0, path.size() - ext.size() - 1);
    std::ostringstream node, ele, face;
    node << TV.rows() << " 3 0 0\n";
    for (Eigen::Index i = 0; i < TV.rows(); ++i) node << i << " " << xyz(TV, i) << "\n";
    ele << TT.rows() << " 4 0\n";
    for (Eigen::Index t = 0; t < TT.rows(); ++t)
      ele << t << " " << TT(t, 0) << " " << TT(t, 1) << " " << TT(t, 2) << " " << TT(t, 3) << "\n";
    face << F.rows() << " 0\n";
    for (Eigen::Index f = 0; f < F.rows(); ++f) face << f << " " << F(f, 0) << " " << F(f, 1) << " " << F(f, 2) << "\n";
    save(stem + ".node", node.str());
    save(stem + ".ele", ele.str());
    save(stem + ".face", face.str());
    return {stem + ".node", stem + ".ele", stem + ".face"};
  }
  throw MeshIoError(path + ": unknown tet mesh format '." + ext + "' (use .mesh, .msh, .vtk, .node or .ele)");
}

}  // namespace meshfix_vol
