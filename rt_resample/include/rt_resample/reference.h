// The scalar double-precision reference path: what every fast path is tested against.
// (Declarations fixed here so the real-time engine can be written against them; implemented in
// rt_resample/src/reference/.)
#pragma once

#include "rt_resample/border.h"
#include "rt_resample/coord_map.h"
#include "rt_resample/image.h"
#include "rt_resample/kernel_def.h"

namespace rt_resample {
namespace reference {

// Replaces samples by the coefficients c = q * f of the kernel (FIR, then IFIR^-1), separably,
// exactly for the border mode (kConstant prefilters half-symmetrically). O(pixels).
void prefilter(ImageView<double> image, const KernelDef& kernel, BorderSpec border);

// out(i, j, ch) = sum_k coeffs_k(ch) phi(map.x - k_x) phi(map.y - k_y), the tensor-product
// reconstruction at every map position, coefficients extended beyond the image by `border`.
// out must be map.width x map.height with coeffs' channel count.
void resample(ImageView<const double> coeffs, const CoordMap& map, const KernelDef& kernel,
              BorderSpec border, ImageView<double> out);

}  // namespace reference
}  // namespace rt_resample
