#include "meshfix_vol/orient_faces.h"

#include <algorithm>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "meshfix_vol/check_input.h"  // InvalidInput

namespace meshfix_vol {

RepairStepReport orient_faces(const Eigen::MatrixXi& F, Eigen::MatrixXi& RF) {
  RepairStepReport r;
  r.name = "face_orientation";
  RF = F;
  const int nf = static_cast<int>(F.rows());
  // Every directed edge as (min vertex, max vertex, face, runs min -> max); sorted, the uses of
  // one undirected edge are adjacent.
  struct Use {
    int lo, hi, face;
    bool forward;
  };
  std::vector<Use> uses;
  uses.reserve(static_cast<size_t>(3 * nf));
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      uses.push_back({std::min(a, b), std::max(a, b), f, a < b});
    }
  std::sort(uses.begin(), uses.end(),
            [](const Use& x, const Use& y) { return std::tie(x.lo, x.hi, x.face) < std::tie(y.lo, y.hi, y.face); });
  // Neighbours through manifold edges; `same`: both faces run the edge the same way, so exactly
  // one of the two must be flipped.
  struct Link {
    int face;
    bool same;
    int lo, hi;
  };
  std::vector<std::vector<Link>> links(static_cast<size_t>(nf));
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    if (j - i == 2 && uses[i].face != uses[i + 1].face) {
      const bool same = uses[i].forward == uses[i + 1].forward;
      links[static_cast<size_t>(uses[i].face)].push_back({uses[i + 1].face, same, uses[i].lo, uses[i].hi});
      links[static_cast<size_t>(uses[i + 1].face)].push_back({uses[i].face, same, uses[i].lo, uses[i].hi});
    }
    i = j;
  }
  // Flood each patch from its lowest face, which keeps its winding; flip[f]: f disagrees with it.
  std::vector<signed char> flip(static_cast<size_t>(nf), -1);
  std::vector<int> patch, stack;
  for (int seed = 0; seed < nf; ++seed) {
    if (flip[static_cast<size_t>(seed)] >= 0) continue;
    patch.clear();
    stack.assign(1, seed);
    flip[static_cast<size_t>(seed)] = 0;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      patch.push_back(f);
      for (const Link& l : links[static_cast<size_t>(f)]) {
        const signed char want = static_cast<signed char>(flip[static_cast<size_t>(f)] ^ (l.same ? 1 : 0));
        signed char& got = flip[static_cast<size_t>(l.face)];
        if (got < 0) {
          got = want;
          stack.push_back(l.face);
        } else if (got != want) {
          throw InvalidInput("cannot orient the faces consistently: the surface is one-sided (a Moebius band or "
                             "Klein bottle: no inside to mesh); the faces " + std::to_string(f) + " and " +
                             std::to_string(l.face) + " at edge (" + std::to_string(l.lo) + ", " +
                             std::to_string(l.hi) + ") meet with both windings on every path between them");
        }
      }
    }
    int disagree = 0;
    for (int f : patch) disagree += flip[static_cast<size_t>(f)];
    const int keep = 2 * disagree > static_cast<int>(patch.size()) ? 1 : 0;  // the fewer flips
    int flipped = 0;
    for (int f : patch)
      if (flip[static_cast<size_t>(f)] != keep) {
        std::swap(RF(f, 1), RF(f, 2));
        ++flipped;
      }
    if (flipped) {
      ++r.count;
      r.faces_flipped += flipped;
    }
  }
  r.note = r.faces_flipped ? std::to_string(r.faces_flipped) + (r.faces_flipped == 1 ? " face" : " faces") +
                                 " flipped to agree with their neighbours, in " + std::to_string(r.count) +
                                 (r.count == 1 ? " patch" : " patches")
                           : "every face agrees with its neighbours";
  return r;
}

}  // namespace meshfix_vol
