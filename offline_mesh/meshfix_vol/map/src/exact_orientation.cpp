#include "meshfix_vol_map/exact_orientation.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace meshfix_vol_map {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
K::Point_3 pt(const Eigen::Vector3d& p) { return K::Point_3(p.x(), p.y(), p.z()); }
}  // namespace

int orient3d_exact(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& d) {
  if (!(a.allFinite() && b.allFinite() && c.allFinite() && d.allFinite())) return 0;
  return static_cast<int>(CGAL::orientation(pt(a), pt(b), pt(c), pt(d)));
}

long long count_nonpositive_tets(const Eigen::MatrixXd& V, const Eigen::MatrixXi& T) {
  long long bad = 0;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    bad += orient3d_exact(V.row(T(t, 0)).transpose(), V.row(T(t, 1)).transpose(),
                          V.row(T(t, 2)).transpose(), V.row(T(t, 3)).transpose()) <= 0;
  return bad;
}

}  // namespace meshfix_vol_map
