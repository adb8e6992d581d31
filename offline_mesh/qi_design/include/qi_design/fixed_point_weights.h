// Fixed-point tap tables for the runtime: row p (phase s = p / phases) holds the W weights
// piece_{W-1-t}(s), t = 0..W-1 (KernelDef's tap convention), in Q(scale_bits) int16. Each row is
// rounded by the largest-remainder method so that it sums exactly to 1 << scale_bits: floor every
// scaled weight, then give the missing units (or take the excess) to the entries with the largest
// (smallest) fractional parts, ties to the lower tap index.
#pragma once

#include <cstdint>
#include <vector>

#include "qi_design/quasi_interpolator.h"

namespace qi_design {

inline constexpr int kFixedPointPhases = 256;
inline constexpr int kFixedPointScaleBits = 14;

// The exact (double) weights, phases * W numbers.
std::vector<double> tap_weights(const QuasiInterpolator& k, int phases);
// Throws std::range_error when a weight does not fit int16.
std::vector<int16_t> fixed_point_weights(const QuasiInterpolator& k, int phases, int scale_bits);
// Largest-remainder rounding of one row whose exact sum is `total` (an integer).
std::vector<int> round_row_largest_remainder(const std::vector<double>& scaled, long total);

}  // namespace qi_design
