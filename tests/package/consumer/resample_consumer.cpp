// A program written against rt_resample's public engine API only (rt_resample/engine/resampler.h,
// kernels.h, warps.h, image.h), as a user of the installed package writes it. Exit 0 when the
// properties below hold, 1 otherwise (each failure printed).
//
// On a synthetic gray8 image (smooth, so that every kernel of the header reproduces it):
//  - the identity map (a rotation by 0 degrees) reproduces the input within 1 LSB;
//  - a rotation by 90 degrees of a square image about its centre maps pixel centres onto pixel
//    centres, so its output is the identity output with the pixels permuted, exactly
//    (warps.h: counter-clockwise on screen, y down: out(X, Y) = in(N-1-Y, X));
//  - a translation by whole pixels shifts the identity output, exactly;
//  - bad input is refused with std::invalid_argument, an unknown kernel name gives nullptr.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "generated/qi_kernels.h"  // the installed generated header, included as in the tree
#include "rt_resample/coord_map.h"
#include "rt_resample/engine/resampler.h"
#include "rt_resample/image.h"
#include "rt_resample/kernels.h"
#include "rt_resample/warps.h"

namespace {

using rt_resample::CoordMap;
using rt_resample::Image;
using rt_resample::engine::PixelFormat;
using rt_resample::engine::Resampler;

int failures = 0;
void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "resample_consumer: FAILED: %s\n", what);
    ++failures;
  }
}

constexpr int kN = 48;

CoordMap warp_map(const rt_resample::Projective& t) {
  return rt_resample::sample_map(kN, kN, rt_resample::projective_map(t, kN, kN));
}

Image<uint8_t> run(const rt_resample::KernelDef& kernel, const Image<uint8_t>& in, const CoordMap& map) {
  Resampler r(kernel, PixelFormat::kGray8, in.width(), in.height(), map);
  Image<uint8_t> out(map.width, map.height, 1);
  r.process(in.view(), out.view());
  return out;
}

}  // namespace

int main() {
  // The generated header's tables, and the same kernels by name.
  check(rt_resample::generated::kKernels[0].name != nullptr, "generated/qi_kernels.h has kernels");
  const rt_resample::KernelDef* kernel = rt_resample::default_kernel();
  if (!kernel) {
    std::fprintf(stderr, "resample_consumer: no default kernel (%s)\n", rt_resample::kernel_names().c_str());
    return 1;
  }
  check(rt_resample::find_kernel("no-such-kernel") == nullptr, "find_kernel of an unknown name is nullptr");
  check(rt_resample::find_kernel(kernel->name) == kernel, "find_kernel finds the default kernel by name");

  // A smooth image (a few LSB per pixel), so reproducing it is a matter of the kernel's order.
  Image<uint8_t> in(kN, kN, 1);
  for (int y = 0; y < kN; ++y)
    for (int x = 0; x < kN; ++x)
      in.view().at(x, y) = uint8_t(std::lround(128 + 60 * std::sin(0.11 * x + 0.3) * std::cos(0.07 * y - 0.2)));

  const double c = (kN - 1) / 2.0;
  const Image<uint8_t> same = run(*kernel, in, warp_map(rt_resample::rotation(0, c, c)));
  int worst = 0;
  for (int y = 0; y < kN; ++y)
    for (int x = 0; x < kN; ++x) worst = std::max(worst, std::abs(int(same.view().at(x, y)) - int(in.view().at(x, y))));
  std::printf("resample_consumer: %s, identity max |out - in| = %d LSB\n", kernel->name, worst);
  check(worst <= 1, "the identity map reproduces the input within 1 LSB");

  const Image<uint8_t> turned = run(*kernel, in, warp_map(rt_resample::rotation(90, c, c)));
  bool permuted = true;
  for (int y = 0; y < kN; ++y)
    for (int x = 0; x < kN; ++x) permuted &= turned.view().at(x, y) == same.view().at(kN - 1 - y, x);
  check(permuted, "a rotation by 90 degrees permutes the identity output's pixels");

  const int dx = 5, dy = 3;
  const Image<uint8_t> moved = run(*kernel, in, warp_map(rt_resample::translation(dx, dy)));
  bool shifted = true;
  for (int y = dy; y < kN; ++y)
    for (int x = dx; x < kN; ++x) shifted &= moved.view().at(x, y) == same.view().at(x - dx, y - dy);
  check(shifted, "a translation by whole pixels shifts the identity output");

  bool refused = false;
  try {
    Resampler bad(*kernel, PixelFormat::kGray8, kN, kN, CoordMap{});
  } catch (const std::invalid_argument& e) {
    refused = true;
    std::printf("resample_consumer: an empty map is refused: %s\n", e.what());
  }
  check(refused, "an empty map is refused with std::invalid_argument");

  if (failures) return 1;
  std::printf("resample_consumer: OK\n");
  return 0;
}
