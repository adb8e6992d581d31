// CGAL translation unit: PMP hole filling on a Surface_mesh built from the arrays.
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED  // fairing solves a sparse system with Eigen (already a dependency)
#endif
#include "meshfix_vol/fill_holes.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <iterator>
#include <sstream>
#include <vector>

#include "meshfix_vol/check_input.h"
#include "meshfix_vol/mean_edge_length.h"

namespace meshfix_vol {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;
}  // namespace

RepairStepReport fill_holes(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int max_hole_edges,
                            Eigen::MatrixXd& FV, Eigen::MatrixXi& FF) {
  RepairStepReport r;
  r.name = "holes";
  Mesh mesh;
  for (Eigen::Index i = 0; i < V.rows(); ++i) mesh.add_vertex(K::Point_3(V(i, 0), V(i, 1), V(i, 2)));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Mesh::Vertex_index c[3] = {Mesh::Vertex_index(F(f, 0)), Mesh::Vertex_index(F(f, 1)),
                                     Mesh::Vertex_index(F(f, 2))};
    if (mesh.add_face(c[0], c[1], c[2]) != Mesh::null_face()) continue;
    // Why CGAL refused it: an edge already run this way by another face (after the orientation
    // step: a third face on an edge), or a corner where it would join two separate fans.
    std::string why = "a corner where it would join separate fans of faces (a non-manifold vertex)";
    for (int k = 0; k < 3; ++k) {
      const Mesh::Halfedge_index h = mesh.halfedge(c[k], c[(k + 1) % 3]);
      if (h != Mesh::null_halfedge() && !mesh.is_border(h)) {
        why = "edge (" + std::to_string(F(f, k)) + ", " + std::to_string(F(f, (k + 1) % 3)) + ") already has face " +
              std::to_string(mesh.face(h).idx()) + " running it the same way (a third face on an edge)";
        break;
      }
    }
    throw InvalidInput("cannot fill holes: face " + std::to_string(f) + " (" + std::to_string(F(f, 0)) + ", " +
                       std::to_string(F(f, 1)) + ", " + std::to_string(F(f, 2)) +
                       ") leaves the surface non-manifold: " + why);
  }
  // One border halfedge per loop.
  std::vector<Mesh::Halfedge_index> loops;
  std::vector<char> seen(mesh.number_of_halfedges(), 0);
  for (Mesh::Halfedge_index h : mesh.halfedges()) {
    if (!mesh.is_border(h) || seen[h.idx()]) continue;
    loops.push_back(h);
    for (Mesh::Halfedge_index g : CGAL::halfedges_around_face(h, mesh)) seen[g.idx()] = 1;
  }
  const double mean_edge = mean_edge_length(V, F);
  std::vector<int> sizes;
  for (Mesh::Halfedge_index h : loops) {
    int n = 0;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (Mesh::Halfedge_index g : CGAL::halfedges_around_face(h, mesh)) {
      ++n;
      const Eigen::Vector3d p = V.row(static_cast<Eigen::Index>(mesh.target(g).idx())).transpose();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if (n > max_hole_edges) {
      std::ostringstream s;
      s.precision(3);
      s << "a hole of " << n << " edges (through vertex " << mesh.target(h).idx() << ", " << (hi - lo).norm() / mean_edge
        << " mean edges across) is larger than --max-hole-edges " << max_hole_edges
        << ": holes that large are left to the user (filling them invents a surface)";
      throw InvalidInput(s.str());
    }
    sizes.push_back(n);
  }
  for (Mesh::Halfedge_index h : loops) {
    std::vector<Mesh::Face_index> faces;
    std::vector<Mesh::Vertex_index> verts;
    PMP::triangulate_refine_and_fair_hole(mesh, h, std::back_inserter(faces), std::back_inserter(verts));
    if (faces.empty()) throw InvalidInput("CGAL found no triangulation of a hole through vertex " +
                                          std::to_string(mesh.target(h).idx()));
    r.faces_added += static_cast<int>(faces.size());
    r.vertices_added += static_cast<int>(verts.size());
  }
  r.count = static_cast<int>(loops.size());
  // Back to arrays: the input's vertices and faces are the first ones, in order (nothing removed).
  FV.resize(static_cast<Eigen::Index>(mesh.number_of_vertices()), 3);
  for (Mesh::Vertex_index v : mesh.vertices()) {
    const K::Point_3& p = mesh.point(v);
    FV.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  for (Eigen::Index i = 0; i < V.rows(); ++i) FV.row(i) = V.row(i);  // bit-exact, whatever CGAL did
  FF.resize(static_cast<Eigen::Index>(mesh.number_of_faces()), 3);
  for (Mesh::Face_index f : mesh.faces()) {
    int k = 0;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      FF(static_cast<Eigen::Index>(f.idx()), k++) = static_cast<int>(v.idx());
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) FF.row(f) = F.row(f);  // same corner order as the input
  std::ostringstream s;
  s << loops.size() << (loops.size() == 1 ? " hole" : " holes");
  if (!sizes.empty()) {
    s << " of ";
    for (size_t i = 0; i < sizes.size() && i < 10; ++i) s << (i ? ", " : "") << sizes[i];
    if (sizes.size() > 10) s << " ...";
    s << " edges";
  }
  r.note = s.str();
  return r;
}

}  // namespace meshfix_vol
