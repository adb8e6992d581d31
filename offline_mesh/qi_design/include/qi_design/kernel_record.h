// Everything qi-design publishes about one kernel: the kernel itself and what is derived from it
// (the KernelDef fields of rt_resample/include/rt_resample/kernel_def.h plus report-only data).
// derive_kernel_record is the single place where the derived data are computed, so the writer
// and the tests that re-derive the committed files use the same definitions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "qi_design/admissibility.h"
#include "qi_design/certify_shift_gain.h"
#include "qi_design/quasi_interpolator.h"
#include "qi_design/shift_gain.h"
#include "qi_design/spectral_factorization.h"

namespace qi_design {

struct KernelRecord {
  QuasiInterpolator kernel;
  std::string kind;          // "optimized", "published" or "baseline"
  int order = 0;             // approximation order L
  double asymptotic_constant = 0;  // (2.70) sqrt(E^(2L)(0)/(2L)!) in angular frequency (rad/sample)
  double F = 0;              // F(d) at the kernel's d
  std::vector<std::pair<double, double>> F_at;  // (d, F(d)) at the comparison bandwidths
  Admissibility admissibility;
  double compounding_db = 0;  // -10 log10 C_30 (compounding_error.h): the compounded-rotation model
  ShiftGain shift;
  // certify_shift_gain(kernel, kStableShiftGain) when shift.gain <= kStableShiftGain (every other
  // kernel: verdict kViolated at shift.gain, not re-run).
  ShiftGainCertificate stable_proof;
  SpectralFactor ifir_factor;  // empty causal when there is no IFIR
  int phases = 0, scale_bits = 0;
  std::vector<int16_t> weights_q;
};

// The comparison bandwidths reported for every kernel: 0.34, 0.35 and 0.5.
const std::vector<double>& comparison_bandwidths();

// Approximation order from the Taylor coefficients of E (first k >= 1 with a significant
// coefficient of w^(2k)); capped at 10.
int approximation_order(const std::vector<long double>& E_series);

KernelRecord derive_kernel_record(const QuasiInterpolator& k, const std::string& kind);

}  // namespace qi_design
