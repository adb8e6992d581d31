// docs/kernels/ material: SVG figures in the manner of the thesis's Figs. 3.7/3.8 (generator,
// quasi-interpolator impulse response, frequency response against the ideal low-pass, error
// kernel), one per degree, our kernel against the best baselines, and kernels.md, the table of
// d, F(d), asymptotic constant and approximation order. SVG is written directly (no plotting
// dependency).
#pragma once

#include <string>
#include <vector>

#include "qi_design/kernel_record.h"

namespace qi_design {

// The taps q_{-kmax}..q_{kmax} of the whole prefilter q = FIR * IFIR^-1, from its DTFT (the
// taps decay geometrically, so kmax = 40 is exact to rounding for every emitted kernel).
std::vector<double> inverse_prefilter_taps(const QuasiInterpolator& k, int kmax);
// The impulse response phi_qi(x) = sum_k q_k phi(x - k) of the quasi-interpolator.
double quasi_interpolator_impulse(const QuasiInterpolator& k, const std::vector<double>& q, double x);

// The degrees' figure names, linear..quintic: dir/<name>.svg.
const std::vector<std::string>& kernel_figure_names();

// The lines that delimit the measured-quality block of kernels.md, which `rt-quality
// --update-kernels-md` fills (bench/quality) and qi-design carries over unchanged.
inline constexpr const char* kQualityBlockBegin = "<!-- rt-quality:begin -->";
inline constexpr const char* kQualityBlockEnd = "<!-- rt-quality:end -->";

// The files of the docs/kernels/ material, as (path, content): dir/<degree>.svg (for the degrees
// present) and dir/kernels.md, into which the quality block of `previous_md` (the kernels.md being
// replaced, "" if none) is copied verbatim (a placeholder block when it has none). qi-design
// writes them (all or none) through rt_resample/atomic_output.h.
std::vector<std::pair<std::string, std::string>> kernel_doc_files(const std::vector<KernelRecord>& records,
                                                                  const std::string& dir,
                                                                  const std::string& previous_md = "");

}  // namespace qi_design
