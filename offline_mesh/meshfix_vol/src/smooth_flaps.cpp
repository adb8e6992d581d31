#include "meshfix_vol/smooth_flaps.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "meshfix_vol/crumpled_vertices.h"
#include "meshfix_vol/mean_edge_length.h"
#include "meshfix_vol/self_intersections.h"
#include "meshfix_vol/tetrahedralize.h"
#include "meshfix_vol/winding_survey.h"
#include "vertex_rings.h"

namespace meshfix_vol {
namespace {

// Faces that are flaps, among `faces` (all when null): at least two edges turning >= cos_limit
// (as the dot product of unit normals, <= cos_limit).
std::vector<int> flaps_among(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                             const std::vector<std::vector<int>>& edge_faces, double cos_limit,
                             const std::vector<char>* faces) {
  // Unit normals of the tested faces and of their neighbours only (called once per smoothing
  // increment with a few zone faces flagged).
  auto normal = [&](int f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    return Eigen::Vector3d((b - a).cross(c - a).normalized());
  };
  std::vector<int> out;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (faces && !(*faces)[static_cast<size_t>(f)]) continue;
    const Eigen::Vector3d nf = normal(static_cast<int>(f));
    int sharp = 0;
    for (int k = 0; k < 3; ++k)
      for (int g : edge_faces[static_cast<size_t>(3 * f + k)])
        if (g != f && nf.dot(normal(g)) <= cos_limit) ++sharp;
    if (sharp >= 2) out.push_back(static_cast<int>(f));
  }
  return out;
}

// For every (face, corner k) the faces across the edge from corner k to k + 1.
std::vector<std::vector<int>> faces_across_edges(const Eigen::MatrixXi& F) {
  std::map<std::pair<int, int>, std::vector<int>> by_edge;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      by_edge[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(f));
    }
  std::vector<std::vector<int>> out(static_cast<size_t>(3 * F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      out[static_cast<size_t>(3 * f + k)] = by_edge[{std::min(a, b), std::max(a, b)}];
    }
  return out;
}

}  // namespace

std::vector<int> flap_faces(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double turn_degrees) {
  return flaps_among(V, F, faces_across_edges(F), std::cos(turn_degrees * M_PI / 180), nullptr);
}

RepairStepReport smooth_flaps(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const FlapOptions& o,
                              Eigen::MatrixXd& UV) {
  RepairStepReport report;
  report.name = "flaps";
  UV = V;
  const auto edge_faces = faces_across_edges(F);
  const double cos_limit = std::cos(o.turn_degrees * M_PI / 180);
  const std::vector<int> flaps = flaps_among(V, F, edge_faces, cos_limit, nullptr);
  const std::vector<int> crumpled = crumpled_vertices(V, F);
  if (flaps.empty() && crumpled.empty()) {
    report.note = "no flap";
    return report;
  }
  const auto nbrs = detail::vertex_neighbours(F, V.rows());
  const auto vfaces = detail::vertex_faces(F, V.rows());
  // Seeds: a flap face (its three vertices) or a crumpled vertex (itself). Groups: seeds sharing
  // a vertex (union-find over the seeds).
  struct Seed {
    bool is_face;
    int index;
    std::vector<int> vertices;
  };
  std::vector<Seed> seeds;
  for (int f : flaps) seeds.push_back({true, f, {F(f, 0), F(f, 1), F(f, 2)}});
  for (int v : crumpled) seeds.push_back({false, v, {v}});
  std::vector<int> parent(seeds.size());
  for (size_t i = 0; i < seeds.size(); ++i) parent[i] = static_cast<int>(i);
  auto root = [&](int i) { return detail::find_root(parent, i); };
  std::map<int, int> first_seed_of_vertex;
  for (size_t i = 0; i < seeds.size(); ++i)
    for (int v : seeds[i].vertices) {
      const auto [it, fresh] = first_seed_of_vertex.emplace(v, static_cast<int>(i));
      if (!fresh) parent[static_cast<size_t>(root(static_cast<int>(i)))] = root(it->second);
    }
  std::map<int, std::vector<int>> groups;
  for (size_t i = 0; i < seeds.size(); ++i) groups[root(static_cast<int>(i))].push_back(static_cast<int>(i));

  const SelfIntersections detector(F);
  const double mean_edge = mean_edge_length(V, F), limit = o.max_displacement * mean_edge;
  const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  std::ostringstream smoothed, left;
  int done = 0, apart = 0;
  // UV's intersecting pairs, detected again only after a group has moved vertices.
  std::vector<std::pair<int, int>> before_pairs;
  std::set<std::pair<int, int>> before;
  bool pairs_current = false;
  std::vector<int> zone_vertex_list;
  for (const auto& entry : groups) {
    std::vector<int> S;
    for (int i : entry.second) S.insert(S.end(), seeds[static_cast<size_t>(i)].vertices.begin(),
                                        seeds[static_cast<size_t>(i)].vertices.end());
    std::sort(S.begin(), S.end());
    S.erase(std::unique(S.begin(), S.end()), S.end());
    // "faces 12,15 and crumpled vertices 7,9": the group's seeds of one kind, with their count.
    auto seeds_named = [&](bool faces) {
      std::ostringstream o;
      int count = 0;
      for (int i : entry.second)
        if (seeds[static_cast<size_t>(i)].is_face == faces) o << (count++ ? "," : "") << seeds[static_cast<size_t>(i)].index;
      return std::make_pair(count, o.str());
    };
    const auto [faces_named, face_list] = seeds_named(true);
    const auto [vertices_named, vertex_list] = seeds_named(false);
    std::ostringstream name;
    if (faces_named) name << (faces_named > 1 ? "faces " : "face ") << face_list;
    if (vertices_named)
      name << (faces_named ? " and " : "") << (vertices_named > 1 ? "crumpled vertices " : "crumpled vertex ") << vertex_list;
    if (!pairs_current) {
      before_pairs = detector.intersecting_pairs(UV);
      before = std::set<std::pair<int, int>>(before_pairs.begin(), before_pairs.end());
      pairs_current = true;
    }
    // The zone of a vertex set: every face touching a moved vertex (where flaps, crumpled
    // vertices, pairs and winding may change), and the vertices of those faces.
    std::vector<char> zone, zone_vertices;
    auto set_zone = [&](const std::vector<int>& moved) {
      zone.assign(static_cast<size_t>(F.rows()), 0);
      zone_vertices.assign(static_cast<size_t>(V.rows()), 0);
      zone_vertex_list.clear();
      for (int v : moved)
        for (int f : vfaces[static_cast<size_t>(v)]) {
          zone[static_cast<size_t>(f)] = 1;
          for (int k = 0; k < 3; ++k)
            if (!zone_vertices[static_cast<size_t>(F(f, k))]) {
              zone_vertices[static_cast<size_t>(F(f, k))] = 1;
              zone_vertex_list.push_back(F(f, k));
            }
        }
    };
    set_zone(S);
    if (o.only_intersecting &&
        std::none_of(before_pairs.begin(), before_pairs.end(), [&](const std::pair<int, int>& p) {
          return zone[static_cast<size_t>(p.first)] || zone[static_cast<size_t>(p.second)];
        })) {
      ++apart;
      continue;
    }
    auto passes = [&](const Eigen::MatrixXd& X) {
      // No edge of the zone below TetGen's relative tolerance (umbrella smoothing can draw two
      // neighbours onto one point: assimp's 3DSMaxExport.STL got an edge of 2.2e-16, which the
      // check then refused).
      for (Eigen::Index f = 0; f < F.rows(); ++f)
        if (zone[static_cast<size_t>(f)])
          for (int k = 0; k < 3; ++k)
            if (!((X.row(F(f, k)) - X.row(F(f, (k + 1) % 3))).norm() >= kMinEdgeExtentRatio * diagonal)) return false;
      const auto pairs = detector.intersecting_pairs(X);
      for (const auto& p : pairs) {
        if (p.first == p.second) return false;  // a degenerate face
        if (!before.count(p) && !zone[static_cast<size_t>(p.first)] && !zone[static_cast<size_t>(p.second)]) return false;
      }
      return survey_winding(X, F, pairs, &zone).min_winding >= 0;
    };
    auto cleared = [&](const Eigen::MatrixXd& X) {
      return flaps_among(X, F, edge_faces, cos_limit, &zone).empty() && crumpled_vertices(X, F, vfaces, zone_vertex_list).empty();
    };
    // The smoothing trajectory of the vertex set, up to the displacement bound; the first clearing
    // increment. After it, past_clearing of the increments again (at least 2), within the bound;
    // none if that would pass max_increments. Returns the furthest state from the clearing one on
    // that passes the checks (the further one has the better shaped triangles), or -1.
    // Only the moved rows are kept per increment (a full copy each increment was most of the
    // step's time on 27k-face models); X is the state being tested.
    std::vector<Eigen::MatrixXd> traj;
    Eigen::MatrixXd X;
    std::vector<int> traj_rows;
    auto load = [&](size_t k) {
      for (size_t i = 0; i < traj_rows.size(); ++i) X.row(traj_rows[i]) = traj[k].row(static_cast<Eigen::Index>(i));
    };
    int cleared_at = -1;
    bool hit_limit = false;
    auto attempt = [&](const std::vector<int>& moved) {
      set_zone(moved);
      X = UV;
      traj_rows = moved;
      Eigen::MatrixXd rows(static_cast<Eigen::Index>(moved.size()), 3);
      for (size_t i = 0; i < moved.size(); ++i) rows.row(static_cast<Eigen::Index>(i)) = UV.row(moved[i]);
      traj.assign(1, rows);
      cleared_at = -1;
      hit_limit = false;
      int last = o.max_increments;
      for (int it = 1; it <= last; ++it) {
        const double disp = detail::umbrella_step_rows(X, moved, nbrs, o.step, V, rows);
        if (disp > limit) {
          hit_limit = true;
          break;
        }
        traj.push_back(rows);
        load(traj.size() - 1);
        if (cleared_at < 0 && cleared(X)) {
          cleared_at = it;
          const int extra = std::max(2, static_cast<int>(std::ceil(o.past_clearing * it)));
          last = it + extra > o.max_increments ? it : it + extra;
        }
      }
      if (cleared_at > 0)
        for (int k = static_cast<int>(traj.size()) - 1; k >= cleared_at; --k) {
          load(static_cast<size_t>(k));
          if (passes(X)) return k;
        }
      return -1;
    };
    // The group's own vertices first; if they cannot clear it, their one ring with them, then
    // the second ring (a crumpled vertex moved alone towards its ring's centre often crumples a
    // neighbour, and a crumpled ring does not uncrumple while it stays where it is).
    int chosen = attempt(S);
    for (int ring = 1; chosen < 0 && ring <= o.max_rings; ++ring) {
      std::vector<int> grown = S;
      for (int v : S) grown.insert(grown.end(), nbrs[static_cast<size_t>(v)].begin(), nbrs[static_cast<size_t>(v)].end());
      std::sort(grown.begin(), grown.end());
      grown.erase(std::unique(grown.begin(), grown.end()), grown.end());
      S = std::move(grown);
      chosen = attempt(S);
    }
    std::ostringstream& out = chosen > 0 ? smoothed : left;
    out << (out.tellp() > 0 ? "; " : "") << name.str();
    if (chosen < 0) {
      if (cleared_at < 0 && !hit_limit)
        out << " (umbrella smoothing of " << S.size() << " vertices does not clear it in " << o.max_increments
            << " increments)";
      else
        out << (cleared_at < 0 ? " (would move more than " : " (its moves fail the exact checks within ")
            << o.max_displacement << " mean edges)";
      continue;
    }
    for (size_t i = 0; i < traj_rows.size(); ++i) UV.row(traj_rows[i]) = traj[static_cast<size_t>(chosen)].row(static_cast<Eigen::Index>(i));
    pairs_current = false;
    ++done;
    out << ": " << S.size() << (S.size() == 1 ? " vertex" : " vertices");
  }
  record_displacements(V, UV, report);
  report.count = done;
  std::string note = smoothed.str();
  if (left.tellp() > 0) note += (note.empty() ? "" : "; ") + std::string("left as they are: ") + left.str();
  if (apart > 0)
    note += (note.empty() ? "" : "; ") + std::to_string(apart) +
            (apart == 1 ? " group without an intersecting pair around it left as it is"
                        : " groups without an intersecting pair around them left as they are");
  report.note = note;
  return report;
}

}  // namespace meshfix_vol
