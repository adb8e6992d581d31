// A per-output-pixel coordinate map: output pixel (i, j) reconstructs the input at
// (x[j * width + i], y[j * width + i]). Pixel centres are at integer coordinates 0..W-1, 0..H-1.
// Every warp (translation, rotation, affine, homography, resize, camera models) is expressed as
// such a map; the real-time engine precomputes its compact static form from it.
#pragma once

#include <vector>

namespace rt_resample {

struct CoordMap {
  int width = 0;   // output size
  int height = 0;
  std::vector<double> x;  // width * height input positions, row-major
  std::vector<double> y;
};

}  // namespace rt_resample
