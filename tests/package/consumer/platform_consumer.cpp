// qiwarp::rt_platform from the installed package: rt-camera's warp map for "rotate:DEG" is the
// map rt_resample's public warps give for the same rotation about the image centre.
#include <cstdio>
#include <string>

#include "platform/warp_processor.h"
#include "rt_resample/warps.h"

int main() {
  const platform::Size size{64, 40};
  std::string desc;
  const rt_resample::CoordMap map = platform::build_warp_map(platform::WarpSpec::parse("rotate:30"), "", size, &desc);
  const rt_resample::CoordMap want = rt_resample::sample_map(
      size.width, size.height,
      rt_resample::projective_map(rt_resample::rotation(30, (size.width - 1) / 2.0, (size.height - 1) / 2.0),
                                  size.width, size.height));
  if (map.width != want.width || map.height != want.height || map.x != want.x || map.y != want.y) {
    std::fprintf(stderr, "platform_consumer: FAILED: build_warp_map(rotate:30) is not rt_resample's rotation map\n");
    return 1;
  }
  std::printf("platform_consumer: OK (%s)\n", desc.c_str());
  return 0;
}
