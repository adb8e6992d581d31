#include "meshfix_vol/unfold_folds.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "meshfix_vol/check_input.h"
#include "meshfix_vol/mean_edge_length.h"
#include "meshfix_vol/self_intersections.h"
#include "vertex_rings.h"

namespace meshfix_vol {
namespace {

using Pairs = std::vector<std::pair<int, int>>;

// Vertex set grown by `rings` rings of neighbours.
std::vector<int> grow(const std::vector<int>& seed, const std::vector<std::vector<int>>& nbrs, int rings) {
  std::vector<char> in(nbrs.size(), 0);
  std::vector<int> out = seed;
  for (int v : seed) in[static_cast<size_t>(v)] = 1;
  size_t begin = 0;
  for (int r = 0; r < rings; ++r) {
    const size_t end = out.size();
    for (size_t i = begin; i < end; ++i)
      for (int w : nbrs[static_cast<size_t>(out[i])])
        if (!in[static_cast<size_t>(w)]) in[static_cast<size_t>(w)] = 1, out.push_back(w);
    begin = end;
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

RepairStepReport unfold_folds(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const UnfoldOptions& o,
                              Eigen::MatrixXd& UV, std::vector<FoldRepair>* details) {
  RepairStepReport report;
  report.name = "folds";
  UV = V;
  if (details) details->clear();
  const SelfIntersections detector(F);
  const Pairs pairs0 = detector.intersecting_pairs(V);
  // The pairs of the accepted state (the input, then after each fold's repair, whose own zone
  // may have changed them): a later fold may not change pairs away from it.
  std::set<std::pair<int, int>> before(pairs0.begin(), pairs0.end());
  const WindingSurvey survey = survey_winding(V, F, pairs0);
  if (survey.folds.empty()) {
    report.note = "no fold";
    return report;
  }
  const double mean_edge = mean_edge_length(V, F), limit = o.max_displacement * mean_edge;
  // (Closed and manifold here: each edge is traversed both ways, so the rings are complete.)
  const auto nbrs = detail::vertex_neighbours(F, V.rows());
  const auto vfaces = detail::vertex_faces(F, V.rows());
  auto faces_of = [&](const std::vector<int>& verts) {
    std::vector<char> mask(static_cast<size_t>(F.rows()), 0);
    for (int v : verts)
      for (int f : vfaces[static_cast<size_t>(v)]) mask[static_cast<size_t>(f)] = 1;
    return mask;
  };
  std::vector<char> pending(static_cast<size_t>(F.rows()), 0);  // faces of the folds after the current one
  // An increment passes when no face is degenerate and every new intersecting pair lies around
  // the fold: one face in the zone (the moved faces and a ring), the other in the zone or next to
  // a face that already crossed the zone (the sheet the fold goes through: only the pairs that
  // were there may change, locally); and, for `cleared`, when no probe around the fold is negative.
  auto assess = [&](const Eigen::MatrixXd& X, const std::vector<char>& zone, bool& cleared) {
    std::vector<char> near = zone;
    {
      std::vector<int> partners;
      for (const auto& [a, b] : before)
        if (a != b && zone[static_cast<size_t>(a)] != zone[static_cast<size_t>(b)])
          partners.push_back(zone[static_cast<size_t>(a)] ? b : a);
      for (int f : partners)
        for (int k = 0; k < 3; ++k)
          for (int g : vfaces[static_cast<size_t>(F(f, k))]) near[static_cast<size_t>(g)] = 1;
    }
    const Pairs pairs = detector.intersecting_pairs(X);
    for (const auto& p : pairs) {
      if (before.count(p)) continue;
      const bool a = zone[static_cast<size_t>(p.first)], b = zone[static_cast<size_t>(p.second)];
      if (p.first == p.second || !(a || b) || !near[static_cast<size_t>(p.first)] || !near[static_cast<size_t>(p.second)])
        return false;
    }
    // A negative region left in the zone that only touches faces of folds still to come is
    // theirs (a fold's zone can reach its neighbour fold), not this fold's.
    cleared = true;
    for (const Fold& left : survey_winding(X, F, pairs, &zone).folds)
      for (int f : left.faces) cleared = cleared && pending[static_cast<size_t>(f)];
    return true;
  };
  std::ostringstream note;
  int fold_index = 0;
  for (const Fold& fold : survey.folds)
    for (int f : fold.faces) pending[static_cast<size_t>(f)] = 1;
  for (const Fold& fold : survey.folds) {
    ++fold_index;
    for (int f : fold.faces) pending[static_cast<size_t>(f)] = 0;
    FoldRepair rep;
    rep.fold = fold;
    {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
      for (int v : fold.vertices) lo = lo.cwiseMin(V.row(v).transpose()), hi = hi.cwiseMax(V.row(v).transpose());
      rep.extent = (hi - lo).norm();
    }
    // An earlier fold's repair may have cleared this one.
    {
      bool cleared = false;
      const std::vector<char> zone = faces_of(grow(fold.vertices, nbrs, 1));
      if (assess(UV, zone, cleared) && cleared) {
        if (details) details->push_back(rep);
        continue;
      }
    }
    bool done = false;
    double reached = 0;
    int tried_vertices = 0;
    for (int ring = 0; ring <= o.max_rings && !done; ++ring) {
      const std::vector<int> S = grow(fold.vertices, nbrs, ring);
      const std::vector<char> zone = faces_of(grow(S, nbrs, 1));
      tried_vertices = static_cast<int>(S.size());
      // The smoothing trajectory of S (increment k: traj[k], traj[0] the start), up to the
      // displacement bound, convergence or max_increments.
      std::vector<Eigen::MatrixXd> traj;
      Eigen::MatrixXd Y = UV;
      auto take = [&] {
        Eigen::MatrixXd P(static_cast<Eigen::Index>(S.size()), 3);
        for (size_t i = 0; i < S.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = Y.row(S[i]);
        traj.push_back(std::move(P));
      };
      take();
      for (int it = 1; it <= o.max_increments; ++it) {
        Eigen::MatrixXd Z;
        double moved = 0;
        const double disp = detail::umbrella_step(Y, S, nbrs, o.step, V, Z, &moved);
        if (disp > limit || moved < 1e-9 * mean_edge) break;
        Y = std::move(Z);
        reached = std::max(reached, disp);
        take();
      }
      const int n = static_cast<int>(traj.size()) - 1;
      // Increment k passes when the exact checks do (assess); the first passing one is found by
      // an exponential then a binary search (each check is a self-intersection query and a
      // winding survey; the states in between are never output, only the chosen one counts).
      auto state = [&](int k) {
        Eigen::MatrixXd X = UV;
        for (size_t i = 0; i < S.size(); ++i) X.row(S[i]) = traj[static_cast<size_t>(k)].row(static_cast<Eigen::Index>(i));
        return X;
      };
      auto passes = [&](int k) {
        if (o.progress) {
          char line[160];
          std::snprintf(line, sizeof line, "fold %d/%zu, ring %d, checking increment %d of %d", fold_index,
                        survey.folds.size(), ring, k, n);
          o.progress((fold_index - 1 + (ring + 0.5) / (o.max_rings + 1)) / static_cast<double>(survey.folds.size()), line);
        }
        bool cleared = false;
        return assess(state(k), zone, cleared) && cleared;
      };
      int lo = 0, hi = -1;
      for (int k = 1; n > 0; k = std::min(2 * k, n)) {
        if (passes(k)) {
          hi = k;
          break;
        }
        lo = k;
        if (k == n) break;
      }
      if (hi < 0) continue;  // not cleared within the bound: one more ring
      while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        (passes(mid) ? hi : lo) = mid;
      }
      const int cleared_at = hi;
      int best_it = cleared_at;
      // A bit past the clearing point (better shaped triangles), if that state passes too.
      const int target = std::min(n, cleared_at + std::max(2, static_cast<int>(std::ceil(o.past_clearing * cleared_at))));
      if (target > cleared_at && passes(target)) best_it = target;
      UV = state(best_it);
      rep.rings = ring;
      rep.increments = best_it;
      rep.clearing_increments = cleared_at;
      for (int v : S) {
        const double d = (UV.row(v) - V.row(v)).norm();
        if (d > 0) ++rep.vertices_moved;
        rep.max_displacement = std::max(rep.max_displacement, d);
      }
      done = true;
    }
    if (!done) {
      std::ostringstream s;
      s.precision(3);
      s << "--repair cannot unfold fold " << fold_index << " of " << survey.folds.size() << " ("
        << describe_folds({fold}).substr(std::string("fold 1: ").size()) << "; " << rep.extent / mean_edge
        << " mean edges across) within --max-repair-displacement " << o.max_displacement
        << " mean edges: smoothing its " << fold.vertices.size() << " vertices";
      if (o.max_rings > 0) s << " and up to " << o.max_rings << " rings around them (" << tried_vertices << " vertices)";
      s << " moved vertices up to " << reached / mean_edge
        << " mean edges without clearing it (a larger fold, e.g. a sheet pulled through the other side, is "
           "not a local repair)";
      throw InvalidInput(s.str());
    }
    if (details) details->push_back(rep);
    const Pairs now = detector.intersecting_pairs(UV);
    before = std::set<std::pair<int, int>>(now.begin(), now.end());
    note << (note.tellp() > 0 ? "; " : "") << "fold " << fold_index << ": " << rep.vertices_moved << " vertices"
         << (rep.rings ? " (" + std::to_string(rep.rings) + " rings grown)" : "");
  }
  // The whole surface, exactly: no negative region may remain or have appeared.
  const Pairs pairs = detector.intersecting_pairs(UV);
  const WindingSurvey after = survey_winding(UV, F, pairs);
  if (after.min_winding < 0)
    throw InvalidInput("--repair: after unfolding " + std::to_string(survey.folds.size()) +
                       " folds the surface still encloses negative winding (" + describe_folds(after.folds) + ")");
  record_displacements(V, UV, report);
  report.count = static_cast<int>(survey.folds.size());
  report.note = note.str();
  return report;
}

}  // namespace meshfix_vol
