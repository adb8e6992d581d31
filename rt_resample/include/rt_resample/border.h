// How the signal is extended beyond the image, for the prefilter and the reconstruction alike.
#pragma once

namespace rt_resample {

enum class Border {
  kHalfSymmetric,   // ... c b a | a b c ... | c b a ...  (thesis (3.29); the default)
  kWholeSymmetric,  // ... c b | a b c ... | b a ...      (mirror about the edge sample)
  kClamp,           // ... a a | a b c ... | c c ...
  kConstant,        // outside the image the output is `fill` (the inside extends half-symmetric)
};

struct BorderSpec {
  Border mode = Border::kHalfSymmetric;
  double fill = 0.0;  // used by kConstant
};

}  // namespace rt_resample
