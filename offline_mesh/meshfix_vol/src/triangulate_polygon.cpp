#include "meshfix_vol/triangulate_polygon.h"

#include <cmath>
#include <cstddef>

namespace meshfix_vol {

namespace {
// The fan from the first of the corners poly[corners[0]], poly[corners[1]], ... (every corner of
// the face when `corners` is null).
void fan(const std::vector<long long>& poly, const std::vector<size_t>* corners, std::vector<long long>& out) {
  const size_t m = corners ? corners->size() : poly.size();
  const auto at = [&](size_t k) { return poly[corners ? (*corners)[k] : k]; };
  for (size_t k = 1; k + 1 < m; ++k) {
    out.push_back(at(0));
    out.push_back(at(k));
    out.push_back(at(k + 1));
  }
}
}  // namespace

void triangulate_polygon(const double* xyz, long long n, const std::vector<long long>& poly,
                         std::vector<long long>& out) {
  const size_t m = poly.size();
  bool in_range = true;
  for (long long v : poly) in_range = in_range && v >= 0 && v < n;
  // Ear clipping costs up to m^3 turn tests: beyond kMaxEarClipCorners (no real face comes
  // near) a face is fanned, so that a hostile file cannot make the reader hang. Triangles, the
  // readers' common case, allocate nothing.
  if (m <= 3 || m > kMaxEarClipCorners || !in_range) return fan(poly, nullptr, out);
  // Newell's normal; the face is projected onto the coordinate plane it is least inclined to,
  // with the two kept axes in cyclic order so that the face turns counter-clockwise there when
  // that normal component is positive (sign s otherwise).
  const auto P = [&](size_t i, int k) { return xyz[3 * poly[i] + k]; };
  double nrm[3] = {0, 0, 0};
  for (size_t i = 0; i < m; ++i) {
    const size_t j = (i + 1) % m;
    nrm[0] += (P(i, 1) - P(j, 1)) * (P(i, 2) + P(j, 2));
    nrm[1] += (P(i, 2) - P(j, 2)) * (P(i, 0) + P(j, 0));
    nrm[2] += (P(i, 0) - P(j, 0)) * (P(i, 1) + P(j, 1));
  }
  int drop = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(nrm[k]) > std::abs(nrm[drop])) drop = k;
  if (!(std::abs(nrm[drop]) > 0)) return fan(poly, nullptr, out);
  const int ua = (drop + 1) % 3, va = (drop + 2) % 3;
  const double s = nrm[drop] > 0 ? 1.0 : -1.0;
  // s * orientation of (a, b, c) in the projection: > 0 when the turn goes with the face.
  const auto turn = [&](size_t a, size_t b, size_t c) {
    return s * ((P(b, ua) - P(a, ua)) * (P(c, va) - P(a, va)) - (P(b, va) - P(a, va)) * (P(c, ua) - P(a, ua)));
  };
  bool convex = true;
  for (size_t i = 0; i < m && convex; ++i) convex = turn((i + m - 1) % m, i, (i + 1) % m) >= 0;
  if (convex) return fan(poly, nullptr, out);
  std::vector<size_t> corners(m);
  for (size_t i = 0; i < m; ++i) corners[i] = i;
  while (corners.size() > 3) {
    const size_t r = corners.size();
    bool cut = false;
    for (size_t t = 0; t < r && !cut; ++t) {
      const size_t a = corners[(t + r - 1) % r], b = corners[t], c = corners[(t + 1) % r];
      if (!(turn(a, b, c) > 0)) continue;  // reflex or flat corner
      bool empty = true;
      for (size_t u = 0; u < r && empty; ++u) {
        const size_t d = corners[u];
        if (d == a || d == b || d == c) continue;
        empty = !(turn(a, b, d) >= 0 && turn(b, c, d) >= 0 && turn(c, a, d) >= 0);
      }
      if (!empty) continue;
      out.push_back(poly[a]);
      out.push_back(poly[b]);
      out.push_back(poly[c]);
      corners.erase(corners.begin() + static_cast<std::ptrdiff_t>(t));
      cut = true;
    }
    if (!cut) return fan(poly, &corners, out);  // the face crosses itself
  }
  fan(poly, &corners, out);
}

}  // namespace meshfix_vol
