// CGAL translation unit: AABB-tree queries (ray-cast winding numbers, closest points).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include "meshfix_vol/winding_number.h"

namespace meshfix_vol {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

std::vector<Triangle> triangles(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  std::vector<Triangle> t;
  t.reserve(static_cast<size_t>(F.rows()));
  auto P = [&](int i) { return K::Point_3(V(i, 0), V(i, 1), V(i, 2)); };
  for (Eigen::Index f = 0; f < F.rows(); ++f) t.emplace_back(P(F(f, 0)), P(F(f, 1)), P(F(f, 2)));
  return t;
}
}  // namespace

Eigen::VectorXi winding_numbers(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                const Eigen::MatrixXd& P) {
  const std::vector<Triangle> tris = triangles(V, F);
  Tree tree(tris.begin(), tris.end());
  tree.accelerate_distance_queries();
  Eigen::VectorXi W(P.rows());
  std::mt19937 rng(12345);
  std::normal_distribution<double> normal;
  std::vector<Tree::Primitive_id> hits;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const K::Point_3 p(P(i, 0), P(i, 1), P(i, 2));
    W[i] = std::numeric_limits<int>::max();
    for (int attempt = 0; attempt < 64; ++attempt) {
      const K::Vector_3 d(normal(rng), normal(rng), normal(rng));
      const K::Point_3 q = p + d;
      const K::Ray_3 ray(p, q);
      hits.clear();
      tree.all_intersected_primitives(ray, std::back_inserter(hits));
      int w = 0;
      bool clean = true;
      for (const auto& id : hits) {
        const Triangle& t = *id;
        const CGAL::Orientation side = CGAL::orientation(t[0], t[1], t[2], p);
        if (side == CGAL::COPLANAR) {
          clean = false;
          break;
        }
        // The ray crosses the triangle's interior only if it passes strictly on one side of each
        // of its three edges.
        const CGAL::Orientation e0 = CGAL::orientation(p, q, t[0], t[1]);
        const CGAL::Orientation e1 = CGAL::orientation(p, q, t[1], t[2]);
        const CGAL::Orientation e2 = CGAL::orientation(p, q, t[2], t[0]);
        if (e0 == CGAL::COPLANAR || e1 == CGAL::COPLANAR || e2 == CGAL::COPLANAR) {
          clean = false;
          break;
        }
        // p in front of the face (the side its normal points to): the ray enters through it.
        w += side == CGAL::POSITIVE ? -1 : 1;
      }
      if (clean) {
        W[i] = w;
        break;
      }
    }
  }
  return W;
}

double hausdorff_distance(const Eigen::MatrixXd& VA, const Eigen::MatrixXi& FA,
                          const Eigen::MatrixXd& VB, const Eigen::MatrixXi& FB) {
  auto one_sided = [](const Eigen::MatrixXd& Vs, const Eigen::MatrixXi& Fs, const Eigen::MatrixXd& Vt,
                      const Eigen::MatrixXi& Ft) {
    const std::vector<Triangle> tris = triangles(Vt, Ft);
    Tree tree(tris.begin(), tris.end());
    tree.accelerate_distance_queries();
    double worst = 0;
    auto probe = [&](const Eigen::Vector3d& x) {
      const K::Point_3 p(x[0], x[1], x[2]);
      worst = std::max(worst, std::sqrt(CGAL::to_double(tree.squared_distance(p))));
    };
    for (Eigen::Index i = 0; i < Vs.rows(); ++i) probe(Vs.row(i));
    for (Eigen::Index f = 0; f < Fs.rows(); ++f) {
      const Eigen::Vector3d a = Vs.row(Fs(f, 0)), b = Vs.row(Fs(f, 1)), c = Vs.row(Fs(f, 2));
      probe((a + b + c) / 3);
      probe((a + b) / 2);
      probe((b + c) / 2);
      probe((c + a) / 2);
    }
    return worst;
  };
  return std::max(one_sided(VA, FA, VB, FB), one_sided(VB, FB, VA, FA));
}

}  // namespace meshfix_vol
