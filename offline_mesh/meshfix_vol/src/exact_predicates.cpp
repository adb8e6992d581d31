#include <Eigen/Dense>
#include "meshfix_vol/exact_predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace meshfix_vol {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
K::Point_3 P(const Eigen::Vector3d& v) { return K::Point_3(v[0], v[1], v[2]); }
}  // namespace

int orient3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             const Eigen::Vector3d& d) {
  return static_cast<int>(CGAL::orientation(P(a), P(b), P(c), P(d)));
}

bool collinear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return CGAL::collinear(P(a), P(b), P(c));
}

}  // namespace meshfix_vol
