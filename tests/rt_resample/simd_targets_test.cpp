#include <doctest/doctest.h>

#include <cstdlib>
#include <string>

#include "rt_resample/simd_targets.h"

TEST_CASE("the forced SIMD target is the one dispatch uses") {
  const auto targets = rt_resample::available_simd_targets();
  REQUIRE(!targets.empty());
  const char* want = std::getenv("QIWARP_SIMD_TARGET");
  if (want && *want) {
    CHECK(rt_resample::active_simd_target() == want);
  } else {
    CHECK(rt_resample::active_simd_target() == targets.front());
  }
  CHECK_FALSE(rt_resample::force_simd_target("NO_SUCH_TARGET"));
  const std::string arch = rt_resample::simd_architecture();
  CHECK((arch == "x86_64" || arch == "aarch64"));
}
