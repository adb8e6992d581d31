// What to tell the user when Ω (map_to_input) found no valid map.
#pragma once

#include <string>

#include "meshfix_vol_map/map_to_input.h"

namespace meshfix_vol_map {

// "" unless Ω ran out of its time budget (the other failures say why themselves). Then, when s
// was still rising in the last tenth of the budget (or the last second) (r.last_advance_seconds): "try a larger
// --omega-seconds"; otherwise Ω had stalled long before (more time would not help): where
// (s, and for how long s had not moved), that this is the method's limitation, and what may.
std::string omega_budget_hint(const MapToInputResult& r, double budget_seconds);

}  // namespace meshfix_vol_map
