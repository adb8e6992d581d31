// The thesis experiment with the published numbers (issue 4): 30 compounded 12-degree rotations of
// skimage's astronaut and camera (Debian python3-skimage), PSNR over the central disc of radius
// 0.4 min(W,H), MSE pooled over channels, peak 255, unclipped float result.
#include <doctest/doctest.h>

#include <string>

#include "platform/image_file.h"
#include "quality_experiments.h"
#include "rt_resample/image_convert.h"
#include "rt_resample/kernels.h"

using namespace rt_resample;

namespace {

Image<double> skimage(const char* name) {
  const std::string p = std::string("/usr/lib/python3/dist-packages/skimage/data/") + name;
  const platform::ImageFile f = platform::read_image(p);  // throws (test fails) when not installed
  REQUIRE(f.format == platform::SampleFormat::kU8);
  return convert_image<double>(f.u8.view());
}

struct Psnr {
  double astronaut, camera;
};

Psnr rotations_psnr(const char* kernel) {
  const KernelDef* k = find_kernel(kernel);
  REQUIRE_MESSAGE(k, "kernel " << kernel << " missing from rt_resample/generated/qi_kernels.h");
  const Psnr p{quality::compounded_rotations(skimage("astronaut.png"), *k).psnr,
               quality::compounded_rotations(skimage("camera.png"), *k).psnr};
  MESSAGE((std::string(kernel) + ": astronaut ") << p.astronaut << " dB, camera " << p.camera
                                                 << " dB");
  return p;
}

void check(const char* kernel, double astronaut, double camera) {
  const Psnr p = rotations_psnr(kernel);
  CHECK(p.astronaut == doctest::Approx(astronaut).epsilon(0.05 / astronaut));
  CHECK(p.camera == doctest::Approx(camera).epsilon(0.05 / camera));
}

}  // namespace

TEST_CASE("30 x 12 degree rotations: published quadratic 34.65 / 34.14 dB") {
  check("sacht-published-quadratic", 34.65, 34.14);
}
TEST_CASE("30 x 12 degree rotations: cardinal cubic O-MOMS 34.14 / 33.69 dB") { check("omoms3", 34.14, 33.69); }
TEST_CASE("30 x 12 degree rotations: bilinear 23.21 / 24.17 dB") { check("bspline1", 23.21, 24.17); }

// qi-design's acceptance (issue 3): our optimized quadratic resamples at least as well as the
// published one, less 0.05 dB, on the same experiment (thesis numbers: 34.65 / 34.14 dB).
TEST_CASE("30 x 12 degree rotations: optimized sacht-quadratic >= published quadratic - 0.05 dB") {
  const Psnr ours = rotations_psnr("sacht-quadratic");
  CHECK(ours.astronaut >= 34.65 - 0.05);
  CHECK(ours.camera >= 34.14 - 0.05);
}
