// CGAL translation unit: PMP self-intersections and the separation-margin query.
#include <Eigen/Dense>
#include "meshfix_vol/self_intersections.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace meshfix_vol {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;
// Below this many boxes the box intersection scans instead of recursing: PMP's value, measured
// 30% faster than CGAL's default (10) on 30k faces.
constexpr std::ptrdiff_t kBoxCutoff = 2000;

Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5 (Voronoi regions of the triangle).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = va + vb + vc;
  if (!(denom > 0)) return a;  // degenerate triangle: any corner is as good
  return a + ab * (vb / denom) + ac * (vc / denom);
}

double segment_distance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                        const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  // Ericson 5.1.9.
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 0 && e <= 0) return r.norm();
  if (a <= 0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + d1 * s) - (p2 + d2 * t)).norm();
}

}  // namespace

namespace {
// Distance of two triangles known not to intersect: the closest pair involves a corner of one
// or two edges.
double separated_triangle_distance(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  double d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d pa = A.row(k).transpose(), pb = B.row(k).transpose();
    d = std::min(d, (pa - closest_on_triangle(pa, B.row(0), B.row(1), B.row(2))).norm());
    d = std::min(d, (pb - closest_on_triangle(pb, A.row(0), A.row(1), A.row(2))).norm());
    for (int l = 0; l < 3; ++l)
      d = std::min(d, segment_distance(A.row(k), A.row((k + 1) % 3), B.row(l), B.row((l + 1) % 3)));
  }
  return d;
}
// Cheap certificate that points p, q lie strictly on one side of face f's plane: the signed
// distances agree in sign and exceed a bound far above their floating-point error (then the
// exact predicate would agree, and a segment pq cannot meet the face).
bool strictly_one_side(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int f, int p, int q) {
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const Eigen::Vector3d u = Eigen::Vector3d(V.row(p)) - a, w = Eigen::Vector3d(V.row(q)) - a;
  const double dp = n.dot(u), dq = n.dot(w);
  const double scale = (b - a).norm() * (c - a).norm() * std::max({u.norm(), w.norm(), (b - a).norm(), (c - a).norm()});
  const double bound = 1e-9 * scale;
  return (dp > bound && dq > bound) || (dp < -bound && dq < -bound);
}

// True when the bounding spheres (centroid, farthest corner) of faces a and b are more than
// margin apart, so the faces are too.
bool spheres_apart(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int a, int b, double margin) {
  const Eigen::RowVector3d ca = (V.row(F(a, 0)) + V.row(F(a, 1)) + V.row(F(a, 2))) / 3.0;
  const Eigen::RowVector3d cb = (V.row(F(b, 0)) + V.row(F(b, 1)) + V.row(F(b, 2))) / 3.0;
  double ra = 0, rb = 0;
  for (int k = 0; k < 3; ++k) {
    ra = std::max(ra, (V.row(F(a, k)) - ca).norm());
    rb = std::max(rb, (V.row(F(b, k)) - cb).norm());
  }
  return (ca - cb).norm() - ra - rb > margin * (1 + 1e-9) + 1e-12 * (ra + rb);
}

}  // namespace

double triangle_distance(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  const K::Triangle_3 ta(K::Point_3(A(0, 0), A(0, 1), A(0, 2)), K::Point_3(A(1, 0), A(1, 1), A(1, 2)),
                         K::Point_3(A(2, 0), A(2, 1), A(2, 2)));
  const K::Triangle_3 tb(K::Point_3(B(0, 0), B(0, 1), B(0, 2)), K::Point_3(B(1, 0), B(1, 1), B(1, 2)),
                         K::Point_3(B(2, 0), B(2, 1), B(2, 2)));
  if (!ta.is_degenerate() && !tb.is_degenerate() && CGAL::do_intersect(ta, tb)) return 0;
  return separated_triangle_distance(A, B);
}

struct SelfIntersections::Impl {
  Eigen::MatrixXi F;
  mutable Mesh mesh;
  void set_points(const Eigen::MatrixXd& V) const {
    if (static_cast<size_t>(V.rows()) != mesh.number_of_vertices())
      throw std::invalid_argument("SelfIntersections: vertex count differs from the connectivity");
    for (Mesh::Vertex_index v : mesh.vertices()) {
      const Eigen::Index i = static_cast<Eigen::Index>(v);
      mesh.point(v) = K::Point_3(V(i, 0), V(i, 1), V(i, 2));
    }
  }
};

SelfIntersections::SelfIntersections(const Eigen::MatrixXi& F) : impl_(std::make_unique<Impl>()) {
  impl_->F = F;
  const int n = F.size() ? F.maxCoeff() + 1 : 0;
  for (int i = 0; i < n; ++i) impl_->mesh.add_vertex(K::Point_3(0, 0, 0));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Mesh::Face_index fi =
        impl_->mesh.add_face(Mesh::Vertex_index(F(f, 0)), Mesh::Vertex_index(F(f, 1)),
                             Mesh::Vertex_index(F(f, 2)));
    if (fi == Mesh::null_face() || static_cast<Eigen::Index>(fi) != f)
      throw std::invalid_argument("SelfIntersections: face " + std::to_string(f) +
                                  " breaks manifold connectivity");
  }
}

SelfIntersections::~SelfIntersections() = default;

std::vector<std::pair<int, int>> SelfIntersections::intersecting_pairs(const Eigen::MatrixXd& V) const {
  impl_->set_points(V);
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> raw;
  PMP::self_intersections(impl_->mesh, std::back_inserter(raw));
  std::vector<std::pair<int, int>> out;
  out.reserve(raw.size());
  for (const auto& [a, b] : raw) {
    const int i = static_cast<int>(a), j = static_cast<int>(b);
    out.emplace_back(std::min(i, j), std::max(i, j));
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool SelfIntersections::any(const Eigen::MatrixXd& V) const {
  impl_->set_points(V);
  return PMP::does_self_intersect(impl_->mesh);
}

Contacts SelfIntersections::contacts(const Eigen::MatrixXd& V, double margin) const {
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int,
                                                         CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;
  const Eigen::MatrixXi& F = impl_->F;
  if (V.rows() != static_cast<Eigen::Index>(impl_->mesh.number_of_vertices()))
    throw std::invalid_argument("SelfIntersections: vertex count differs from the connectivity");
  std::vector<K::Point_3> P;
  P.reserve(static_cast<size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) P.emplace_back(V(i, 0), V(i, 1), V(i, 2));
  Contacts out;
  std::vector<Box> boxes;
  std::vector<CGAL::Bbox_3> tight(static_cast<size_t>(F.rows()));
  boxes.reserve(static_cast<size_t>(F.rows()));
  const double h = 0.5 * margin;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const K::Point_3 &p = P[static_cast<size_t>(F(f, 0))], &q = P[static_cast<size_t>(F(f, 1))],
                     &r = P[static_cast<size_t>(F(f, 2))];
    if (CGAL::collinear(p, q, r)) {  // as PMP: a degenerate face is reported as (f, f)
      out.intersecting.emplace_back(static_cast<int>(f), static_cast<int>(f));
      continue;
    }
    const CGAL::Bbox_3 b = p.bbox() + q.bbox() + r.bbox();
    tight[static_cast<size_t>(f)] = b;
    boxes.emplace_back(CGAL::Bbox_3(b.xmin() - h, b.ymin() - h, b.zmin() - h, b.xmax() + h, b.ymax() + h, b.zmax() + h),
                       static_cast<int>(f));
  }
  std::vector<const Box*> ptr;
  ptr.reserve(boxes.size());
  for (const Box& b : boxes) ptr.push_back(&b);
  auto callback = [&](const Box* ba, const Box* bb) {
    const int a = std::min(ba->info(), bb->info()), b = std::max(ba->info(), bb->info());
    int shared = 0, sa = -1, sb = -1;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (F(a, i) == F(b, j)) ++shared, sa = i, sb = j;
    const bool overlap = CGAL::do_overlap(tight[static_cast<size_t>(a)], tight[static_cast<size_t>(b)]);
    auto pt = [&](int f, int k) -> const K::Point_3& { return P[static_cast<size_t>(F(f, (k + 3) % 3))]; };
    if (shared >= 2) {
      if (!overlap) return;
      // Shared edge: they intersect only if folded onto each other (coplanar, same side).
      int oa = 0, ob = 0;  // corners not on the shared edge
      for (int i = 0; i < 3; ++i) {
        bool in_b = false, in_a = false;
        for (int j = 0; j < 3; ++j) in_b |= F(a, i) == F(b, j), in_a |= F(b, i) == F(a, j);
        if (!in_b) oa = i;
        if (!in_a) ob = i;
      }
      const K::Point_3 &e0 = pt(a, oa + 1), &e1 = pt(a, oa + 2), &ra = pt(a, oa), &rb = pt(b, ob);
      if (CGAL::coplanar(e0, e1, ra, rb) && CGAL::coplanar_orientation(e0, e1, ra, rb) == CGAL::POSITIVE)
        out.intersecting.emplace_back(a, b);
      return;
    }
    if (shared == 1) {
      if (!overlap) return;
      // Shared vertex: the edge opposite it in one face must meet the other face.
      const K::Segment_3 ea(pt(a, sa + 1), pt(a, sa + 2)), eb(pt(b, sb + 1), pt(b, sb + 2));
      const CGAL::Bbox_3 &boxa = tight[static_cast<size_t>(a)], &boxb = tight[static_cast<size_t>(b)];
      const bool hit = (CGAL::do_overlap(eb.bbox(), boxa) && !strictly_one_side(V, F, a, F(b, (sb + 1) % 3), F(b, (sb + 2) % 3)) &&
                        CGAL::do_intersect(K::Triangle_3(pt(a, 0), pt(a, 1), pt(a, 2)), eb)) ||
                       (CGAL::do_overlap(ea.bbox(), boxb) && !strictly_one_side(V, F, b, F(a, (sa + 1) % 3), F(a, (sa + 2) % 3)) &&
                        CGAL::do_intersect(K::Triangle_3(pt(b, 0), pt(b, 1), pt(b, 2)), ea));
      if (hit) out.intersecting.emplace_back(a, b);
      return;
    }
    const K::Triangle_3 ta(pt(a, 0), pt(a, 1), pt(a, 2)), tb(pt(b, 0), pt(b, 1), pt(b, 2));
    if (overlap && CGAL::do_intersect(ta, tb)) {
      out.intersecting.emplace_back(a, b);
      return;
    }
    if (margin <= 0 || spheres_apart(V, F, a, b, margin)) return;
    Eigen::Matrix3d A, B;
    for (int k = 0; k < 3; ++k) {
      A.row(k) = V.row(F(a, k));
      B.row(k) = V.row(F(b, k));
    }
    const double d = separated_triangle_distance(A, B);
    if (d < margin) out.near.push_back({a, b, d});
  };
  CGAL::box_self_intersection_d(ptr.begin(), ptr.end(), callback, kBoxCutoff);
  std::sort(out.intersecting.begin(), out.intersecting.end());
  std::sort(out.near.begin(), out.near.end(), [](const NearPair& x, const NearPair& y) {
    return std::make_pair(x.first, x.second) < std::make_pair(y.first, y.second);
  });
  return out;
}

std::vector<NearPair> SelfIntersections::near_pairs(const Eigen::MatrixXd& V, double margin) const {
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int,
                                                         CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;
  const Eigen::MatrixXi& F = impl_->F;
  std::vector<Box> boxes;
  boxes.reserve(static_cast<size_t>(F.rows()));
  const double h = 0.5 * margin;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    double lo[3], hi[3];
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min({V(F(f, 0), c), V(F(f, 1), c), V(F(f, 2), c)}) - h;
      hi[c] = std::max({V(F(f, 0), c), V(F(f, 1), c), V(F(f, 2), c)}) + h;
    }
    boxes.emplace_back(CGAL::Bbox_3(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]), static_cast<int>(f));
  }
  std::vector<NearPair> out;
  // Box ids are their addresses: the algorithm must work on pointers to these boxes, not on the
  // copies box_self_intersection_d would make of a box range.
  std::vector<const Box*> ptr;
  ptr.reserve(boxes.size());
  for (const Box& b : boxes) ptr.push_back(&b);
  auto callback = [&](const Box* a, const Box* b) {
    // Ordered so that the same pair always gets the bit-identical distance.
    const int fa = std::min(a->info(), b->info()), fb = std::max(a->info(), b->info());
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (F(fa, i) == F(fb, j)) return;
    Eigen::Matrix3d A, B;
    for (int k = 0; k < 3; ++k) {
      A.row(k) = V.row(F(fa, k));
      B.row(k) = V.row(F(fb, k));
    }
    const double d = separated_triangle_distance(A, B);  // cheap; exact test only when close
    if (d < margin && triangle_distance(A, B) > 0) out.push_back({fa, fb, d});
  };
  CGAL::box_self_intersection_d(ptr.begin(), ptr.end(), callback, kBoxCutoff);
  std::sort(out.begin(), out.end(), [](const NearPair& x, const NearPair& y) {
    return std::make_pair(x.first, x.second) < std::make_pair(y.first, y.second);
  });
  return out;
}

}  // namespace meshfix_vol
