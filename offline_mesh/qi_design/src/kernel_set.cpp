#include "qi_design/kernel_set.h"

#include "qi_design/baseline_kernels.h"

namespace qi_design {

std::vector<QuasiInterpolator> baseline_kernels() {
  std::vector<QuasiInterpolator> k = {nearest_kernel()};
  for (int n = 1; n <= 5; ++n) k.push_back(bspline_kernel(n));
  for (int n : {2, 3, 5}) k.push_back(omoms_kernel(n));
  k.push_back(keys_kernel(-0.5));
  k.push_back(mitchell_kernel(1.0 / 3, 1.0 / 3));
  k.push_back(dodgson_kernel());
  k.push_back(schaum3_kernel());
  return k;
}

std::vector<QuasiInterpolator> published_kernels() {
  return {sacht_published_linear(), sacht_published_quadratic()};
}

}  // namespace qi_design
