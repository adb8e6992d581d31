// The set of kernels qi-design emits, in the order of the generated files: baselines, the
// thesis's published kernels, then the optimizer's results (appended by the caller).
#pragma once

#include <vector>

#include "qi_design/kernel_record.h"

namespace qi_design {

// nearest, bspline1..5, omoms2, omoms3, omoms5, keys (a = -1/2), mitchell (B = C = 1/3),
// dodgson, schaum3.
std::vector<QuasiInterpolator> baseline_kernels();
// sacht-published-linear, sacht-published-quadratic.
std::vector<QuasiInterpolator> published_kernels();

}  // namespace qi_design
