// rt-warp: file in, file out resampling with the quasi-interpolating kernels.
// Until the rt_resample core lands only --simd-targets works; everything else exits 2 and says so.
#include <cstdio>
#include <cstring>

#include "rt_resample/simd_targets.h"

namespace {

const char kHelp[] =
    "usage: rt-warp [options] IN OUT\n"
    "       rt-warp --simd-targets\n"
    "\n"
    "Resamples an image through a geometric warp (rotation, translation, affine, homography,\n"
    "resize, lens undistortion) with an optimized quasi-interpolator.\n"
    "\n"
    "STATUS: warping is NOT IMPLEMENTED YET in this build (it comes with the rt_resample core);\n"
    "any warp request exits with status 2.\n"
    "\n"
    "  --simd-targets   print the build architecture and the Highway SIMD targets this CPU runs,\n"
    "                   best first (the one marked * is what dispatch picks)\n"
    "  -h, --help       this text\n";

int print_simd_targets() {
  const auto active = rt_resample::active_simd_target();
  std::printf("architecture: %s\nhighway targets:", rt_resample::simd_architecture());
  for (const auto& t : rt_resample::available_simd_targets()) {
    std::printf(" %s%s", t.c_str(), t == active ? "*" : "");
  }
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && (!std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help"))) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (argc == 2 && !std::strcmp(argv[1], "--simd-targets")) return print_simd_targets();
  std::fputs("rt-warp: warping is not implemented yet (see --help)\n", stderr);
  return 2;
}
