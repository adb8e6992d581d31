// CGAL translation unit: PMP hole filling on a Surface_mesh built from the arrays.
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED  // fairing solves a sparse system with Eigen (already a dependency)
#endif
#include "meshfix_vol/fill_holes.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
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
Eigen::RowVector3d mesh_point(const Mesh& mesh, Mesh::Vertex_index v) {
  const K::Point_3& p = mesh.point(v);
  return Eigen::RowVector3d(p.x(), p.y(), p.z());
}

// The vertex sequence of a border loop cut into loops that pass no vertex twice, each in the same
// direction: a b v c d v e becomes v c d and a b v e.
std::vector<std::vector<Mesh::Vertex_index>> simple_loops(const std::vector<Mesh::Vertex_index>& ring) {
  std::vector<std::vector<Mesh::Vertex_index>> out;
  std::vector<Mesh::Vertex_index> stack;
  for (Mesh::Vertex_index v : ring) {
    const auto at = std::find(stack.begin(), stack.end(), v);
    if (at == stack.end()) {
      stack.push_back(v);
      continue;
    }
    out.emplace_back(at, stack.end());
    stack.erase(at + 1, stack.end());
  }
  if (stack.size() >= 3) out.push_back(stack);
  return out;
}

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
  }
  // Filled one loop at a time, each as it is when its turn comes: where a vertex lies on two
  // loops (two sheets touching there), filling one re-links the border at that vertex, so a loop
  // listed above may have become part of another. A fill never leaves a border halfedge, so one
  // pass over the halfedges reaches every loop.
  int pinched = 0, fans = 0, filled = 0;  // loops through a vertex twice, the fans closing them
  const size_t border_scan = mesh.number_of_halfedges();
  std::vector<char> skip(border_scan, 0);      // border of a loop filled in the arrays
  std::vector<Eigen::RowVector3d> hubs;        // their fans' new vertices
  std::vector<std::array<int, 3>> pinched_faces;  // their faces; vertex -k: the k-th of hubs
  for (size_t i = 0; i < border_scan; ++i) {
    const Mesh::Halfedge_index h(static_cast<Mesh::size_type>(i));
    if (!mesh.is_border(h) || skip[i]) continue;
    ++filled;
    std::vector<Mesh::Vertex_index> ring;
    for (Mesh::Halfedge_index g : CGAL::halfedges_around_face(h, mesh)) ring.push_back(mesh.target(g));
    sizes.push_back(static_cast<int>(ring.size()));
    std::vector<Mesh::Face_index> faces;
    std::vector<Mesh::Vertex_index> verts;
    PMP::triangulate_refine_and_fair_hole(mesh, h, std::back_inserter(faces), std::back_inserter(verts));
    if (faces.empty()) {
      // CGAL never adds an edge the mesh already has (it would give that edge four faces), and no
      // triangulation of this loop avoids them all.
      std::vector<Mesh::Vertex_index> sorted = ring;
      std::sort(sorted.begin(), sorted.end());
      if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
        // The loop passes a vertex twice or more: holes touching at a corner (in CGAL's pig.stl,
        // triangles missing every other one around a vertex), whose faces there form separate
        // fans. Cut at such vertices into simple loops, each closed by its triangle (3 edges) or
        // a fan from a new vertex at its centroid, which joins the fans into one. The halfedge
        // mesh cannot take these faces one by one (its border at that vertex runs from each hole
        // into the other, and re-linking it needs a third gap), so they go straight to the
        // arrays, unrefined; the mesh keeps the loop as border, skipped.
        for (const std::vector<Mesh::Vertex_index>& l : simple_loops(ring)) {
          if (l.size() == 3) {  // a missing triangle (STL drop-outs): the triangle itself
            pinched_faces.push_back({static_cast<int>(l[0].idx()), static_cast<int>(l[1].idx()), static_cast<int>(l[2].idx())});
            r.faces_added += 1;
            ++fans;
            continue;
          }
          Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
          for (Mesh::Vertex_index v : l) c += mesh_point(mesh, v);
          hubs.push_back(c / static_cast<double>(l.size()));
          const int hub = -static_cast<int>(hubs.size());  // numbered after the mesh's vertices, below
          for (size_t j = 0; j < l.size(); ++j)
            pinched_faces.push_back({static_cast<int>(l[j].idx()), static_cast<int>(l[(j + 1) % l.size()].idx()), hub});
          r.faces_added += static_cast<int>(l.size());
          r.vertices_added += 1;
          ++fans;
        }
        for (Mesh::Halfedge_index g : CGAL::halfedges_around_face(h, mesh)) skip[g.idx()] = 1;
        ++pinched;
        continue;
      }
      std::ostringstream m;
      m << "CGAL found no triangulation of a hole of " << ring.size() << " edges through vertex "
        << mesh.target(h).idx()
        << " that adds no edge the mesh already has: the faces around the hole use every chord it needs "
           "(as on the back of a flat, open patch, which has no inside to fill)";
      throw InvalidInput(m.str());
    }
    r.faces_added += static_cast<int>(faces.size());
    r.vertices_added += static_cast<int>(verts.size());
  }
  r.count = filled;
  // Back to arrays: the input's vertices and faces are the first ones, in order (nothing removed);
  // then the mesh's new ones, then the fans of loops through a vertex twice.
  const Eigen::Index mesh_vertices = static_cast<Eigen::Index>(mesh.number_of_vertices());
  const Eigen::Index mesh_faces = static_cast<Eigen::Index>(mesh.number_of_faces());
  FV.resize(mesh_vertices + static_cast<Eigen::Index>(hubs.size()), 3);
  for (size_t k = 0; k < hubs.size(); ++k) FV.row(mesh_vertices + static_cast<Eigen::Index>(k)) = hubs[k];
  for (Mesh::Vertex_index v : mesh.vertices()) FV.row(static_cast<Eigen::Index>(v.idx())) = mesh_point(mesh, v);
  for (Eigen::Index i = 0; i < V.rows(); ++i) FV.row(i) = V.row(i);  // bit-exact, whatever CGAL did
  FF.resize(mesh_faces + static_cast<Eigen::Index>(pinched_faces.size()), 3);
  for (size_t k = 0; k < pinched_faces.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      const int v = pinched_faces[k][static_cast<size_t>(c)];
      FF(mesh_faces + static_cast<Eigen::Index>(k), c) = v >= 0 ? v : static_cast<int>(mesh_vertices) - v - 1;
    }
  for (Mesh::Face_index f : mesh.faces()) {
    int k = 0;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      FF(static_cast<Eigen::Index>(f.idx()), k++) = static_cast<int>(v.idx());
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) FF.row(f) = F.row(f);  // same corner order as the input
  std::ostringstream s;
  s << filled << (filled == 1 ? " hole" : " holes");
  if (!sizes.empty()) {
    s << " of ";
    for (size_t i = 0; i < sizes.size() && i < 10; ++i) s << (i ? ", " : "") << sizes[i];
    if (sizes.size() > 10) s << " ...";
    s << " edges";
  }
  if (pinched)
    s << " (" << pinched << (pinched == 1 ? " passes" : " pass") << " a vertex more than once: cut there into " << fans
      << " loops, each closed by its triangle or a fan from a new vertex)";
  r.note = s.str();
  return r;
}

}  // namespace meshfix_vol
