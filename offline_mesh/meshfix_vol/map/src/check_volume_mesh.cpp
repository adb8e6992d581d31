// The validator's own exact predicate (CGAL), topology and JSON. Deliberately independent of the
// map code in this library and of meshfix-vol I: it reuses nothing that builds meshes.
#include "meshfix_vol_map/check_volume_mesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <set>
#include <unordered_map>
#include <utility>

#include "text_tokens.h"

namespace meshfix_vol_map {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
constexpr size_t kMaxExamples = 5;

// Faces of a positive tet (a, b, c, d) with outward orientation, indexed by the opposite corner.
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

struct Key {
  std::array<int, 3> v;
  bool operator==(const Key& o) const { return v == o.v; }
};
struct KeyHash {
  size_t operator()(const Key& k) const {
    uint64_t h = 1469598103934665603ull;
    for (int x : k.v) h = (h ^ static_cast<uint32_t>(x)) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};

// Sorted key and the parity of the permutation that sorts (a, b, c): +1 even, -1 odd.
Key sorted_key(int a, int b, int c, int& parity) {
  std::array<int, 3> s = {a, b, c};
  parity = 1;
  if (s[0] > s[1]) std::swap(s[0], s[1]), parity = -parity;
  if (s[1] > s[2]) std::swap(s[1], s[2]), parity = -parity;
  if (s[0] > s[1]) std::swap(s[0], s[1]), parity = -parity;
  return {s};
}

struct FaceUse {
  int count = 0;
  int parity_sum = 0;  // sum of the orientations induced by the tets
  int tet = -1, corner = -1, parity = 0;  // first use
  int tet2 = -1, corner2 = -1;
};

double dihedral_min_max(const Eigen::Vector3d p[4], double& mx) {
  // Angle at edge (i, j) between faces (i, j, k) and (i, j, l).
  static constexpr int kEdge[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                      {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  double mn = 180;
  mx = 0;
  for (const auto& e : kEdge) {
    const Eigen::Vector3d ax = (p[e[1]] - p[e[0]]).normalized();
    Eigen::Vector3d u = p[e[2]] - p[e[0]], w = p[e[3]] - p[e[0]];
    u -= ax * ax.dot(u);
    w -= ax * ax.dot(w);
    const double nu = u.norm(), nw = w.norm();
    double ang = 0;
    if (nu > 0 && nw > 0) ang = std::acos(std::clamp(u.dot(w) / (nu * nw), -1.0, 1.0)) * 180 / M_PI;
    mn = std::min(mn, ang);
    mx = std::max(mx, ang);
  }
  return mn;
}

void note(std::vector<std::string>& errors, long long count, const std::string& msg) {
  if (static_cast<size_t>(count) <= kMaxExamples) errors.push_back(msg);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

VolumeMeshCheck check_volume_mesh(const Eigen::MatrixXd& TV, const Eigen::MatrixXi& T,
                                  const Eigen::MatrixXd& V0, const Eigen::MatrixXi& F) {
  VolumeMeshCheck c;
  const long long nv = TV.rows(), nt = T.rows(), n0 = V0.rows(), nf = F.rows();
  c.num_vertices = nv;
  c.num_tets = nt;
  c.num_input_vertices = n0;
  c.num_input_faces = nf;
  auto& E = c.errors;

  // 1. boundary positions, bit for bit.
  for (long long i = 0; i < nv; ++i)
    if (!TV.row(i).allFinite()) {
      ++c.non_finite_vertices;
      note(E, c.non_finite_vertices, "vertex " + std::to_string(i) + " is not finite");
    }
  for (long long i = 0; i < n0; ++i) {
    if (i >= nv) {
      c.boundary_vertex_mismatches += n0 - nv;
      E.push_back("the mesh has " + std::to_string(nv) + " vertices, the input " +
                  std::to_string(n0) + ": input vertices " + std::to_string(nv) + ".. missing");
      c.max_boundary_deviation = INFINITY;
      break;
    }
    bool same = true;
    for (int k = 0; k < 3; ++k) same = same && same_bits(TV(i, k), V0(i, k));
    const double dev = (TV.row(i) - V0.row(i)).stableNorm();  // a 1-ulp move of a denormal stays > 0
    c.max_boundary_deviation = std::max(c.max_boundary_deviation, std::isnan(dev) ? INFINITY : dev);
    if (!same) {
      ++c.boundary_vertex_mismatches;
      note(E, c.boundary_vertex_mismatches,
           "boundary vertex " + std::to_string(i) + " is (" + fmt(TV(i, 0)) + ", " + fmt(TV(i, 1)) +
               ", " + fmt(TV(i, 2)) + "), the input has (" + fmt(V0(i, 0)) + ", " + fmt(V0(i, 1)) +
               ", " + fmt(V0(i, 2)) + ")");
    }
  }

  // 0. indices; tets with bad indices take no part in the other checks.
  std::vector<char> good(nt, 1);
  for (long long t = 0; t < nt; ++t) {
    bool ok = true;
    for (int k = 0; k < 4; ++k) ok = ok && T(t, k) >= 0 && T(t, k) < nv;
    for (int a = 0; a < 4 && ok; ++a)
      for (int b = a + 1; b < 4; ++b) ok = ok && T(t, a) != T(t, b);
    if (!ok) {
      good[t] = 0;
      ++c.bad_index_tets;
      note(E, c.bad_index_tets,
           "tet " + std::to_string(t) + " (" + std::to_string(T(t, 0)) + " " + std::to_string(T(t, 1)) +
               " " + std::to_string(T(t, 2)) + " " + std::to_string(T(t, 3)) +
               ") has an index out of range or repeated");
    }
  }

  // 3. exact orientation and quality.
  c.min_dihedral_deg = 180;
  c.min_volume = INFINITY;
  for (long long t = 0; t < nt; ++t) {
    if (!good[t]) continue;
    Eigen::Vector3d p[4];
    for (int k = 0; k < 4; ++k) p[k] = TV.row(T(t, k)).transpose();
    if (!(p[0].allFinite() && p[1].allFinite() && p[2].allFinite() && p[3].allFinite())) {
      ++c.degenerate_tets;
      continue;
    }
    auto P = [&](int k) { return K::Point_3(p[k].x(), p[k].y(), p[k].z()); };
    const CGAL::Orientation o = CGAL::orientation(P(0), P(1), P(2), P(3));
    const double vol = (p[1] - p[0]).dot((p[2] - p[0]).cross(p[3] - p[0])) / 6;
    c.min_volume = std::min(c.min_volume, vol);
    c.total_volume += vol;
    if (o == CGAL::NEGATIVE) {
      ++c.negative_tets;
      note(E, c.negative_tets, "tet " + std::to_string(t) + " is inverted (exact orientation negative)");
    } else if (o == CGAL::COPLANAR) {
      ++c.degenerate_tets;
      note(E, c.degenerate_tets, "tet " + std::to_string(t) + " is flat (exact orientation zero)");
    } else {
      double mx = 0;
      c.min_dihedral_deg = std::min(c.min_dihedral_deg, dihedral_min_max(p, mx));
      c.max_dihedral_deg = std::max(c.max_dihedral_deg, mx);
    }
  }
  if (c.min_volume == INFINITY) c.min_volume = 0;

  // 2 + 4. faces: count, orientation, boundary versus input.
  std::unordered_map<Key, FaceUse, KeyHash> faces;
  faces.reserve(static_cast<size_t>(nt) * 3);
  for (long long t = 0; t < nt; ++t) {
    if (!good[t]) continue;
    for (int k = 0; k < 4; ++k) {
      int parity = 0;
      const Key key = sorted_key(T(t, kFace[k][0]), T(t, kFace[k][1]), T(t, kFace[k][2]), parity);
      FaceUse& u = faces[key];
      if (u.count == 0) u.tet = static_cast<int>(t), u.corner = k, u.parity = parity;
      else if (u.count == 1) u.tet2 = static_cast<int>(t), u.corner2 = k;
      ++u.count;
      u.parity_sum += parity;
    }
  }
  std::unordered_map<Key, int, KeyHash> input;  // key -> parity of the input triangle
  for (long long f = 0; f < nf; ++f) {
    int parity = 0;
    const Key key = sorted_key(F(f, 0), F(f, 1), F(f, 2), parity);
    if (!input.emplace(key, parity).second) {
      ++c.duplicate_input_faces;
      note(E, c.duplicate_input_faces, "input triangle " + std::to_string(f) + " appears twice");
    }
  }
  auto face_name = [](const Key& k) {
    return "(" + std::to_string(k.v[0]) + " " + std::to_string(k.v[1]) + " " + std::to_string(k.v[2]) + ")";
  };
  for (const auto& [key, u] : faces) {
    if (u.count > 2) {
      ++c.overshared_faces;
      note(E, c.overshared_faces, "face " + face_name(key) + " is shared by " + std::to_string(u.count) + " tets");
    } else if (u.count == 2 && u.parity_sum != 0) {
      ++c.inconsistent_faces;
      note(E, c.inconsistent_faces,
           "face " + face_name(key) + ": tets " + std::to_string(u.tet) + " and " + std::to_string(u.tet2) +
               " lie on the same side of it (inconsistent orientation)");
    }
    const auto in = input.find(key);
    if (u.count == 1) {
      if (in == input.end()) {
        ++c.extra_boundary_faces;
        note(E, c.extra_boundary_faces,
             "boundary face " + face_name(key) + " of tet " + std::to_string(u.tet) + " is not an input triangle");
      } else if (in->second != u.parity) {
        ++c.reversed_boundary_faces;
        note(E, c.reversed_boundary_faces,
             "boundary face " + face_name(key) + " is oriented against the input triangle");
      }
    }
  }
  for (const auto& [key, parity] : input) {
    const auto it = faces.find(key);
    if (it == faces.end() || it->second.count != 1) {
      ++c.missing_boundary_faces;
      note(E, c.missing_boundary_faces,
           "input triangle " + face_name(key) + " is " +
               (it == faces.end() ? std::string("no face of any tet")
                                  : "shared by " + std::to_string(it->second.count) + " tets, not a boundary face"));
    }
  }

  // 4. vertex stars: face-connected, link a sphere (interior) or a disk (on the boundary).
  std::vector<std::vector<int>> star(nv);
  for (long long t = 0; t < nt; ++t)
    if (good[t])
      for (int k = 0; k < 4; ++k) star[T(t, k)].push_back(static_cast<int>(t));
  std::vector<int> parent;
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (long long v = 0; v < nv; ++v) {
    const auto& s = star[v];
    if (s.empty()) {
      ++c.unused_vertices;
      note(E, c.unused_vertices, "vertex " + std::to_string(v) + " belongs to no tet");
      continue;
    }
    // Link: triangles opposite v; link edges are the faces (v, a, b) of the star.
    std::unordered_map<int, int> local;  // tet -> index in s
    for (size_t i = 0; i < s.size(); ++i) local[s[i]] = static_cast<int>(i);
    parent.resize(s.size());
    std::iota(parent.begin(), parent.end(), 0);
    std::set<int> link_vertices;
    std::set<std::pair<int, int>> link_edges;
    bool on_boundary = false, overshared = false;
    for (int t : s) {
      int kv = 0;
      while (T(t, kv) != v) ++kv;
      for (int k = 0; k < 4; ++k) {
        if (k == kv) continue;
        link_vertices.insert(T(t, k));
        // face of t containing v: the one opposite corner k
        int parity = 0;
        const Key key = sorted_key(T(t, kFace[k][0]), T(t, kFace[k][1]), T(t, kFace[k][2]), parity);
        const FaceUse& u = faces[key];
        if (u.count == 1) on_boundary = true;
        if (u.count > 2) overshared = true;
        if (u.count == 2) {
          const int other = u.tet == t ? u.tet2 : u.tet;
          const auto it = local.find(other);
          if (it != local.end()) parent[find(it->second)] = find(local[t]);
        }
        int a = -1, b = -1;
        for (int j = 0; j < 4; ++j)
          if (j != kv && j != k) (a < 0 ? a : b) = T(t, j);
        link_edges.insert({std::min(a, b), std::max(a, b)});
      }
    }
    int components = 0;
    for (size_t i = 0; i < s.size(); ++i) components += find(static_cast<int>(i)) == static_cast<int>(i);
    const long long chi = static_cast<long long>(link_vertices.size()) -
                          static_cast<long long>(link_edges.size()) + static_cast<long long>(s.size());
    const long long want = on_boundary ? 1 : 2;
    if (components != 1 || chi != want || overshared) {
      ++c.non_manifold_vertices;
      note(E, c.non_manifold_vertices,
           "vertex " + std::to_string(v) + " is non-manifold: its star has " + std::to_string(components) +
               " face-connected component(s), link Euler characteristic " + std::to_string(chi) +
               " (a " + (on_boundary ? "disk needs 1)" : "sphere needs 2)"));
    }
  }

  c.valid = nt > 0 && c.bad_index_tets == 0 && c.boundary_vertex_mismatches == 0 &&
            c.non_finite_vertices == 0 && c.missing_boundary_faces == 0 &&
            c.reversed_boundary_faces == 0 && c.extra_boundary_faces == 0 &&
            c.duplicate_input_faces == 0 && c.negative_tets == 0 && c.degenerate_tets == 0 &&
            c.overshared_faces == 0 && c.inconsistent_faces == 0 &&
            c.non_manifold_vertices == 0 && c.unused_vertices == 0;
  if (nt == 0) E.push_back("the mesh has no tetrahedra");
  return c;
}

namespace {
std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char ch : detail::to_valid_utf8(s)) {  // a path or message may hold a bad file's bytes
    if (ch == '"' || ch == '\\') o += '\\', o += ch;
    else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", ch);
      o += buf;
    } else o += ch;
  }
  return o + "\"";
}
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

std::string volume_mesh_check_json(const VolumeMeshCheck& c, const std::string& mesh_path,
                                   const std::string& input_path) {
  std::string j = "{\n  \"valid\": " + std::string(c.valid ? "true" : "false") + ",\n  \"readable\": true";
  auto add = [&](const char* k, const std::string& v) { j += ",\n  \"" + std::string(k) + "\": " + v; };
  auto num = [&](const char* k, long long v) { add(k, std::to_string(v)); };
  if (!mesh_path.empty()) add("mesh", json_string(mesh_path));
  if (!input_path.empty()) add("input", json_string(input_path));
  num("num_vertices", c.num_vertices);
  num("num_tets", c.num_tets);
  num("num_input_vertices", c.num_input_vertices);
  num("num_input_faces", c.num_input_faces);
  j += ",\n  \"requirements\": {";
  j += "\n    \"boundary_at_input_positions\": " + std::string(c.boundary_vertex_mismatches == 0 && c.non_finite_vertices == 0 ? "true" : "false");
  j += ",\n    \"input_triangles_are_exactly_the_boundary\": " +
       std::string(c.missing_boundary_faces == 0 && c.reversed_boundary_faces == 0 &&
                           c.extra_boundary_faces == 0 && c.duplicate_input_faces == 0 ? "true" : "false");
  j += ",\n    \"all_tets_positive_exact\": " + std::string(c.inverted() == 0 && c.bad_index_tets == 0 ? "true" : "false");
  j += ",\n    \"combinatorial_3_manifold\": " +
       std::string(c.overshared_faces == 0 && c.inconsistent_faces == 0 && c.non_manifold_vertices == 0 &&
                           c.unused_vertices == 0 && c.bad_index_tets == 0 ? "true" : "false");
  j += "\n  }";
  num("bad_index_tets", c.bad_index_tets);
  num("boundary_vertex_mismatches", c.boundary_vertex_mismatches);
  add("max_boundary_deviation", json_number(c.max_boundary_deviation));
  num("non_finite_vertices", c.non_finite_vertices);
  num("missing_boundary_faces", c.missing_boundary_faces);
  num("reversed_boundary_faces", c.reversed_boundary_faces);
  num("extra_boundary_faces", c.extra_boundary_faces);
  num("duplicate_input_faces", c.duplicate_input_faces);
  num("inverted", c.inverted());
  num("negative_tets", c.negative_tets);
  num("degenerate_tets", c.degenerate_tets);
  num("overshared_faces", c.overshared_faces);
  num("inconsistent_faces", c.inconsistent_faces);
  num("non_manifold_vertices", c.non_manifold_vertices);
  num("unused_vertices", c.unused_vertices);
  add("min_dihedral_deg", json_number(c.min_dihedral_deg));
  add("max_dihedral_deg", json_number(c.max_dihedral_deg));
  add("min_volume", json_number(c.min_volume));
  add("total_volume", json_number(c.total_volume));
  j += ",\n  \"errors\": [";
  for (size_t i = 0; i < c.errors.size(); ++i) j += (i ? ",\n    " : "\n    ") + json_string(c.errors[i]);
  j += c.errors.empty() ? "]" : "\n  ]";
  return j + "\n}\n";
}

}  // namespace meshfix_vol_map
