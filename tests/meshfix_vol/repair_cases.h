// Inputs for the --repair tests (doctest and CLI, through meshfix-vol-repair-cases): a local fold
// of negative winding number, a hole, a triangle soup, built from the library's shapes.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <string>

#include "meshfix_vol/mean_edge_length.h"
#include "meshfix_vol/shapes.h"

namespace meshfix_vol_test {

// A pancake (the unit sphere flattened to half-thickness c) with one vertex of its top sheet
// pushed down through the bottom sheet, `poke` mean edge lengths below it (and a third of an
// edge sideways, so that it does not pass through a vertex): the spike's tip below the bottom
// sheet is a small region of winding number -1, bounded by the spike's faces and the bottom
// faces it pierces. Returns the pushed vertex.
inline int poked_pancake(double poke, Eigen::MatrixXd& V, Eigen::MatrixXi& F, double c = 0.15) {
  meshfix_vol::pulled_through_sphere(0.0, 12, 16, V, F);
  V.col(2) *= c;
  const double h = meshfix_vol::mean_edge_length(V, F);
  int tip = -1;  // the top vertex closest to (0.45, 0.1)
  double best = 1e300;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    if (V(i, 2) <= 0.05 * c) continue;
    const double d = std::hypot(V(i, 0) - 0.45, V(i, 1) - 0.1);
    if (d < best) best = d, tip = static_cast<int>(i);
  }
  const double x = V(tip, 0) + h / 3, y = V(tip, 1);
  const double bottom = -c * std::sqrt(std::max(0.0, 1 - x * x - y * y));
  V.row(tip) << x, y, bottom - poke * h;
  return tip;
}

// The unit sphere with two neighbouring faces removed: one hole of four edges; every vertex
// still used.
inline void holed_sphere(Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  meshfix_vol::pulled_through_sphere(0.0, 10, 12, V, F);
  // Faces 40 and 41 share an edge in tube_mesh's quad order (one quad split in two).
  Eigen::MatrixXi G(F.rows() - 2, 3);
  for (Eigen::Index f = 0, g = 0; f < F.rows(); ++f)
    if (f != 40 && f != 41) G.row(g++) = F.row(f);
  F = G;
}

// The mesh as an ASCII STL triangle soup whose corners are perturbed by up to `jitter` (relative
// to the mean edge length) so that no two copies of a vertex have the same bits, plus one
// degenerate triangle (two corners at the same point) on an edge, as exporters write them.
inline bool write_jittered_stl(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                               double jitter) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  const double h = meshfix_vol::mean_edge_length(V, F);
  unsigned state = 12345;
  auto noise = [&] {
    state = state * 1103515245u + 12345u;
    return ((state >> 8) / 16777216.0 - 0.5) * 2 * jitter * h;
  };
  std::fprintf(f, "solid soup\n");
  auto facet = [&](const Eigen::RowVector3d& a, const Eigen::RowVector3d& b, const Eigen::RowVector3d& c) {
    std::fprintf(f, " facet normal 0 0 0\n  outer loop\n");
    for (const Eigen::RowVector3d* p : {&a, &b, &c})
      std::fprintf(f, "   vertex %.17g %.17g %.17g\n", (*p)(0), (*p)(1), (*p)(2));
    std::fprintf(f, "  endloop\n endfacet\n");
  };
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    Eigen::RowVector3d p[3];
    for (int k = 0; k < 3; ++k) p[k] = V.row(F(t, k)) + Eigen::RowVector3d(noise(), noise(), noise());
    facet(p[0], p[1], p[2]);
  }
  // A needle on the first face's first edge: corners a, a, b (exporters leave these on thin parts).
  facet(V.row(F(0, 1)), V.row(F(0, 0)), V.row(F(0, 0)));
  std::fprintf(f, "endsolid soup\n");
  return std::fclose(f) == 0;
}

}  // namespace meshfix_vol_test
