// doctest main shared by every suite.
//
// QIWARP_SIMD_TARGET=<Highway target name> forces rt_resample's dispatch to that target before any
// test runs; when this build or CPU lacks it, the suite exits 77, which CTest reports as skipped.
// The chosen architecture and target are printed so the test log says what really ran.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "rt_resample/simd_targets.h"

int main(int argc, char** argv) {
  if (const char* want = std::getenv("QIWARP_SIMD_TARGET"); want && *want) {
    if (!rt_resample::force_simd_target(want)) {
      std::string have;
      for (const auto& t : rt_resample::available_simd_targets()) have += " " + t;
      std::printf("[simd] %s: target %s not available (have:%s): skipped\n",
                  rt_resample::simd_architecture(), want, have.c_str());
      return 77;
    }
  }
  std::printf("[simd] %s: running on %s\n", rt_resample::simd_architecture(),
              rt_resample::active_simd_target().c_str());
  doctest::Context context(argc, argv);
  return context.run();
}
