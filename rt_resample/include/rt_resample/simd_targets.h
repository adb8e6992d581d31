// SIMD target selection for rt_resample's Highway kernels.
//
// Every kernel is compiled for all targets Highway 1.0.3 attains on the build architecture
// (x86: SSSE3, SSE4, AVX2, AVX3 = AVX-512; aarch64: NEON, SVE, SVE2, SVE_256, SVE2_128, plus the
// portable baseline) and picked at run time by HWY_DYNAMIC_DISPATCH. Tests and benchmarks force a
// target with force_simd_target() to compare each against the scalar reference.
#pragma once

#include <string>
#include <vector>

namespace rt_resample {

// Names (Highway's spelling, e.g. "AVX3", "SVE_256") of the compiled targets this CPU supports,
// best first.
std::vector<std::string> available_simd_targets();

// Name of the target HWY_DYNAMIC_DISPATCH currently selects.
std::string active_simd_target();

// Restricts dispatch to the named target. Returns false (and changes nothing) when the target was
// not compiled in or the CPU lacks it. force_simd_target("") restores the automatic choice.
bool force_simd_target(const std::string& name);

// Name of the build architecture: "x86_64", "aarch64" or "other".
const char* simd_architecture();

}  // namespace rt_resample
