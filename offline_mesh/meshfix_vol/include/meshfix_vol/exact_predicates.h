// Exact geometric predicates (CGAL's filtered exact kernel), kept behind plain Eigen types so that
// only one translation unit pays for CGAL's kernel headers.
#pragma once

#include <Eigen/Core>

namespace meshfix_vol {

// Sign (+1, 0, -1) of det[b-a, c-a, d-a], decided exactly: +1 when d lies on the side of the
// plane (a, b, c) that (b-a) x (c-a) points to. A tet (a, b, c, d) is positive when it is +1.
int orient3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             const Eigen::Vector3d& d);

// True when a, b, c lie exactly on one line (a zero-area triangle).
bool collinear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace meshfix_vol
