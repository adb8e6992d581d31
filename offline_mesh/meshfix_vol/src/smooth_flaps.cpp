#include "meshfix_vol/smooth_flaps.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "meshfix_vol/mean_edge_length.h"
#include "meshfix_vol/self_intersections.h"
#include "meshfix_vol/winding_survey.h"
#include "vertex_rings.h"

namespace meshfix_vol {
namespace {

// Faces that are flaps, among `faces` (all when null): at least two edges turning >= cos_limit
// (as the dot product of unit normals, <= cos_limit).
std::vector<int> flaps_among(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                             const std::vector<std::vector<int>>& edge_faces, double cos_limit,
                             const std::vector<char>* faces) {
  std::vector<Eigen::Vector3d> n(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    n[static_cast<size_t>(f)] = (b - a).cross(c - a).normalized();
  }
  std::vector<int> out;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (faces && !(*faces)[static_cast<size_t>(f)]) continue;
    int sharp = 0;
    for (int k = 0; k < 3; ++k)
      for (int g : edge_faces[static_cast<size_t>(3 * f + k)])
        if (g != f && n[static_cast<size_t>(f)].dot(n[static_cast<size_t>(g)]) <= cos_limit) ++sharp;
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
  if (flaps.empty()) {
    report.note = "no flap";
    return report;
  }
  const auto nbrs = detail::vertex_neighbours(F, V.rows());
  const auto vfaces = detail::vertex_faces(F, V.rows());
  // Groups: flap faces sharing a vertex (union-find over the flaps).
  std::vector<int> parent(flaps.size());
  for (size_t i = 0; i < flaps.size(); ++i) parent[i] = static_cast<int>(i);
  auto root = [&](int i) { return detail::find_root(parent, i); };
  std::map<int, int> first_flap_of_vertex;
  for (size_t i = 0; i < flaps.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const auto [it, fresh] = first_flap_of_vertex.emplace(F(flaps[i], k), static_cast<int>(i));
      if (!fresh) parent[static_cast<size_t>(root(static_cast<int>(i)))] = root(it->second);
    }
  std::map<int, std::vector<int>> groups;
  for (size_t i = 0; i < flaps.size(); ++i) groups[root(static_cast<int>(i))].push_back(flaps[i]);

  const SelfIntersections detector(F);
  const double mean_edge = mean_edge_length(V, F), limit = o.max_displacement * mean_edge;
  std::ostringstream smoothed, left;
  int done = 0, apart = 0;
  for (const auto& entry : groups) {
    const std::vector<int>& group = entry.second;
    std::vector<int> S;
    for (int f : group)
      for (int k = 0; k < 3; ++k) S.push_back(F(f, k));
    std::sort(S.begin(), S.end());
    S.erase(std::unique(S.begin(), S.end()), S.end());
    // The zone: every face touching a moved vertex (where flaps, pairs and winding may change).
    std::vector<char> zone(static_cast<size_t>(F.rows()), 0);
    for (int v : S)
      for (int f : vfaces[static_cast<size_t>(v)]) zone[static_cast<size_t>(f)] = 1;
    const std::vector<std::pair<int, int>> before_pairs = detector.intersecting_pairs(UV);
    const std::set<std::pair<int, int>> before(before_pairs.begin(), before_pairs.end());
    if (o.only_intersecting &&
        std::none_of(before_pairs.begin(), before_pairs.end(), [&](const std::pair<int, int>& p) {
          return zone[static_cast<size_t>(p.first)] || zone[static_cast<size_t>(p.second)];
        })) {
      ++apart;
      continue;
    }
    auto passes = [&](const Eigen::MatrixXd& X) {
      const auto pairs = detector.intersecting_pairs(X);
      for (const auto& p : pairs) {
        if (p.first == p.second) return false;  // a degenerate face
        if (!before.count(p) && !zone[static_cast<size_t>(p.first)] && !zone[static_cast<size_t>(p.second)]) return false;
      }
      return survey_winding(X, F, pairs, &zone).min_winding >= 0;
    };
    // The smoothing trajectory, up to the displacement bound; the first clearing increment.
    // After the clearing increment, past_clearing of the increments again (at least 2), within the
    // bound; none if that would pass max_increments.
    std::vector<Eigen::MatrixXd> traj{UV};
    int cleared_at = -1, last = o.max_increments;
    for (int it = 1; it <= last; ++it) {
      Eigen::MatrixXd Z;
      if (detail::umbrella_step(traj.back(), S, nbrs, o.step, V, Z) > limit) break;
      traj.push_back(std::move(Z));
      if (cleared_at < 0 && flaps_among(traj.back(), F, edge_faces, cos_limit, &zone).empty()) {
        cleared_at = it;
        const int extra = std::max(2, static_cast<int>(std::ceil(o.past_clearing * it)));
        last = it + extra > o.max_increments ? it : it + extra;
      }
    }
    // The furthest state from the clearing one on that passes the checks (the further one has
    // the better shaped triangles), else the group is left.
    int chosen = -1;
    if (cleared_at > 0)
      for (int k = static_cast<int>(traj.size()) - 1; k >= cleared_at && chosen < 0; --k)
        if (passes(traj[static_cast<size_t>(k)])) chosen = k;
    std::ostringstream& out = chosen > 0 ? smoothed : left;
    out << (out.tellp() > 0 ? "; " : "") << "face" << (group.size() > 1 ? "s " : " ");
    for (size_t i = 0; i < group.size(); ++i) out << (i ? "," : "") << group[i];
    if (chosen < 0) {
      out << (cleared_at < 0 ? " (would move more than " : " (its moves fail the exact checks within ")
          << o.max_displacement << " mean edges)";
      continue;
    }
    UV = traj[static_cast<size_t>(chosen)];
    ++done;
    out << ": " << S.size() << " vertices";
  }
  record_displacements(V, UV, report);
  report.count = done;
  std::string note = smoothed.str();
  if (left.tellp() > 0) note += (note.empty() ? "" : "; ") + std::string("left as they are: ") + left.str();
  if (apart > 0)
    note += (note.empty() ? "" : "; ") + std::to_string(apart) + (apart == 1 ? " flap" : " flaps") +
            " without an intersecting pair around it left as it is";
  report.note = note;
  return report;
}

}  // namespace meshfix_vol
