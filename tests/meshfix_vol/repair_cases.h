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

// A crumpled vertex (crumpled_vertices.h) on the sphere pulled_through_sphere(0, 10, 12): for the
// vertex v in the middle of the vertex list and two neighbours a and c next to each other around
// it (faces (v, a, b) and (v, b, c) share the edge v-b), a moves to (1 - t) a + t c and c to
// t a + (1 - t) c. With t past 1/2 they have passed each other: v's ring, seen from v, runs ...,
// c's side, b, a's side, ... and two of its arcs cross. V is the moved sphere, V_sphere the
// sphere as it was. Returns v, or -1 if the sphere had no such neighbours (never).
inline int crumpled_sphere(double t, Eigen::MatrixXd& V, Eigen::MatrixXi& F, Eigen::MatrixXd* V_sphere = nullptr) {
  meshfix_vol::pulled_through_sphere(0.0, 10, 12, V, F);
  if (V_sphere) *V_sphere = V;
  const int v = static_cast<int>(V.rows()) / 2;
  int a = -1, b = -1, c = -1;
  for (Eigen::Index f = 0; f < F.rows() && a < 0; ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) == v) a = F(f, (k + 1) % 3), b = F(f, (k + 2) % 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) == v && F(f, (k + 1) % 3) == b) c = F(f, (k + 2) % 3);
  if (c < 0) return -1;
  const Eigen::RowVector3d pa = V.row(a), pc = V.row(c);
  V.row(a) = (1 - t) * pa + t * pc;
  V.row(c) = t * pa + (1 - t) * pc;
  return v;
}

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

// The pancake with one vertex of its top sheet moved `shift` mean edges sideways (+x) and `dz`
// mean edges above the top sheet there (dz < 0: below it, inside): the faces of its umbrella on
// the +x side turn over their outer neighbours, one of them folded back along two edges (a
// flap, smooth_flaps.h). With shift 1.2, dz -0.05: valid input (no intersecting pair, no
// negative winding) with one flap. Returns the moved vertex.
inline int flapped_pancake(double shift, double dz, Eigen::MatrixXd& V, Eigen::MatrixXi& F, double c = 0.15) {
  meshfix_vol::pulled_through_sphere(0.0, 12, 16, V, F);
  V.col(2) *= c;
  const double h = meshfix_vol::mean_edge_length(V, F);
  int tip = -1;  // the top vertex closest to (0.45, 0.1), as poked_pancake's
  double best = 1e300;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    if (V(i, 2) <= 0.05 * c) continue;
    const double d = std::hypot(V(i, 0) - 0.45, V(i, 1) - 0.1);
    if (d < best) best = d, tip = static_cast<int>(i);
  }
  const double x = V(tip, 0) + shift * h, y = V(tip, 1);
  V.row(tip) << x, y, c * std::sqrt(std::max(0.0, 1 - x * x - y * y)) + dz * h;
  return tip;
}

// The genus-1 version of the pancake (issue #16: a model with a handle whose fold is repaired must
// map): a torus of radii 1 and 0.25 around the z axis, flattened to half its height, with the top
// vertex of its tube at angle 0.26 around the axis pushed down through the bottom sheet, `poke`
// mean edge lengths below it (a third of an edge sideways). 48 x 16 vertices, outward oriented.
// Returns the pushed vertex.
inline int poked_torus(double poke, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  const int nu = 48, nv = 16;  // nv divisible by 4: a vertex at the top of the tube
  const double R = 1, r = 0.25, c = 0.5, pi = 3.14159265358979323846;
  V.resize(nu * nv, 3);
  F.resize(2 * nu * nv, 3);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
      V.row(i * nv + j) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), c * r * std::sin(v);
    }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      // (a, b, cc, d) = (i, j), (i+1, j), (i+1, j+1), (i, j+1): d/du x d/dv points outwards.
      const int a = i * nv + j, b = ((i + 1) % nu) * nv + j, cc = ((i + 1) % nu) * nv + (j + 1) % nv,
                d = i * nv + (j + 1) % nv;
      F.row(2 * (i * nv + j)) << a, b, cc;
      F.row(2 * (i * nv + j) + 1) << a, cc, d;
    }
  const double h = meshfix_vol::mean_edge_length(V, F);
  const int tip = 2 * nv + nv / 4;  // i = 2 (u = 0.26), j = nv / 4 (the top of the tube)
  const double x = V(tip, 0) + h / 3, y = V(tip, 1);
  const double rho = std::hypot(x, y);
  const double bottom = -c * std::sqrt(std::max(0.0, r * r - (rho - R) * (rho - R)));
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
