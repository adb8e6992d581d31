#include "rt_resample/simd_targets.h"

#include <hwy/highway.h>
#include <hwy/targets.h>

#include <atomic>

namespace rt_resample {
namespace {

// The target force_simd_target() chose (0: automatic). Highway's only hook is a test mock of the
// supported set, which also hides the real set; remember ours so queries can restore it.
std::atomic<int64_t> g_forced{0};

void apply_mock(int64_t targets) {
  hwy::SetSupportedTargetsForTest(targets);
  // Dispatch tables cache their choice; make them pick again.
  hwy::GetChosenTarget().Update(hwy::SupportedTargets());
}

std::vector<int64_t> real_targets() {
  hwy::SetSupportedTargetsForTest(0);
  std::vector<int64_t> t = hwy::SupportedAndGeneratedTargets();
  apply_mock(g_forced.load());
  return t;
}

}  // namespace

std::vector<std::string> available_simd_targets() {
  // Highway's bits grow as targets get worse: lowest bit first is best first.
  std::vector<std::string> names;
  for (int64_t t : real_targets()) names.emplace_back(hwy::TargetName(t));
  return names;
}

std::string active_simd_target() {
  const int64_t t = hwy::SupportedTargets() & HWY_TARGETS;
  return hwy::TargetName(t & ~(t - 1));  // lowest set bit = the best enabled target
}

bool force_simd_target(const std::string& name) {
  if (name.empty()) {
    g_forced = 0;
    apply_mock(0);
    return true;
  }
  for (int64_t t : real_targets()) {
    if (name == hwy::TargetName(t)) {
      g_forced = t;
      apply_mock(t);
      return true;
    }
  }
  return false;
}

const char* simd_architecture() {
#if HWY_ARCH_X86_64
  return "x86_64";
#elif HWY_ARCH_ARM_A64
  return "aarch64";
#else
  return "other";
#endif
}

}  // namespace rt_resample
