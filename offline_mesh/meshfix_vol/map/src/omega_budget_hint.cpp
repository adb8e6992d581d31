#include "meshfix_vol_map/omega_budget_hint.h"

#include <algorithm>
#include <cstdio>

namespace meshfix_vol_map {

std::string omega_budget_hint(const MapToInputResult& r, double budget) {
  if (r.valid || r.message.find("time budget") == std::string::npos) return "";
  const double idle = std::max(0.0, r.seconds - r.last_advance_seconds);
  char b[640];
  // At least 1 s: one step of a large mesh can take that long (and a tiny budget is no stall).
  if (idle <= std::max(0.1 * budget, 1.0)) {
    std::snprintf(b, sizeof b, "Ω was still progressing when its %.0f s budget ran out (s = %.3g): try a larger --omega-seconds",
                  budget, r.reached);
  } else {
    std::snprintf(b, sizeof b,
                  "Ω stalled at s = %.3g: s had not moved for the last %.0f s of %.0f s, so a larger --omega-seconds "
                  "is unlikely to help (the thesis's limitation: the homotopy from U_0 to V_0 gets stuck where tets "
                  "flatten); what may help: a U_0 closer to the input (more reverse-flow --iterations, a smaller "
                  "--tolerance), a finer tet mesh (--max-volume), or --repair if the model has folds or faces turned over "
                  "their neighbours (flaps)",
                  r.reached, idle, r.seconds);
  }
  return b;
}

}  // namespace meshfix_vol_map
