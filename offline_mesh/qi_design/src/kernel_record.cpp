#include "qi_design/kernel_record.h"

#include <cmath>

#include "qi_design/compounding_error.h"
#include "qi_design/error_kernel.h"
#include "qi_design/fixed_point_weights.h"
#include "qi_design/objective.h"

namespace qi_design {

const std::vector<double>& comparison_bandwidths() {
  static const std::vector<double> d = {0.34, 0.35, 0.5};
  return d;
}

int approximation_order(const std::vector<long double>& E_series) {
  // A structurally zero coefficient is rounding noise of the series products: relative to the
  // natural size (2 pi)^(2k) / (2k)! of the k-th coefficient it is ~1e-17; a real one is far above
  // 1e-9 for every kernel of degree <= 7.
  long double scale = 1;
  const long double tp = 2 * 3.141592653589793238462643383279502884L;
  for (int k = 1; k < static_cast<int>(E_series.size()) && k <= 10; ++k) {
    scale *= tp * tp / ((2 * k - 1) * (2 * k));
    if (std::fabs(E_series[k]) > 1e-9L * scale) return k;
  }
  return 10;
}

KernelRecord derive_kernel_record(const QuasiInterpolator& k, const std::string& kind) {
  validate_quasi_interpolator(k);
  KernelRecord r;
  r.kernel = k;
  r.kind = kind;
  const ErrorKernel ek(k);
  r.order = approximation_order(ek.E_series());
  // E_series is in w (cycles per sample); the literature (and the thesis's 0.0004 between
  // Dodgson and Mitchell-Netravali) uses angular frequency, E ~ C^2 (2 pi w)^(2L).
  r.asymptotic_constant = std::sqrt(static_cast<double>(std::fabs(ek.E_series()[r.order]))) /
                          std::pow(2 * M_PI, r.order);
  r.F = k.d > 0 ? static_cast<double>(objective_F(ek, k.d)) : 0.0;
  for (double d : comparison_bandwidths()) r.F_at.emplace_back(d, static_cast<double>(objective_F(ek, d)));
  r.admissibility = check_admissibility(k);
  r.compounding_db = compounding_error_db(ek);
  r.shift = shift_gain(k);
  if (r.shift.gain <= kStableShiftGain) {
    r.stable_proof = certify_shift_gain(k, kStableShiftGain);
  } else {
    r.stable_proof.verdict = ShiftGainCertificate::Verdict::kViolated;
    r.stable_proof.limit = kStableShiftGain;
    r.stable_proof.upper_bound = r.stable_proof.max_seen = r.shift.gain;
    r.stable_proof.tau_max = r.shift.tau, r.stable_proof.w_max = r.shift.w;
  }
  if (k.ifir.size() > 1) r.ifir_factor = spectral_factorization(k.ifir);
  r.phases = kFixedPointPhases;
  r.scale_bits = kFixedPointScaleBits;
  r.weights_q = fixed_point_weights(k, r.phases, r.scale_bits);
  return r;
}

}  // namespace qi_design
