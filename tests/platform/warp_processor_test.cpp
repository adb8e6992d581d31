// The warp processors rt-camera runs: the real-time engine agrees with rt_resample's double
// reference path to 1 LSB on the synthetic pattern (undistortion and a rotation), through the
// same FrameProcessor interface the pipeline uses.
#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include "platform/synthetic_source.h"
#include "platform/warp_processor.h"
#include "rt_resample/kernels.h"

using namespace platform;

namespace {
int max_difference(FrameProcessor& a, FrameProcessor& b, Size size, int channels, long* beyond) {
  rt_resample::Image<uint8_t> in(size.width, size.height, channels);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      for (int c = 0; c < channels; ++c) in.view().at(x, y, c) = synthetic_pattern_value(x, y, channels == 1 ? 1 : c, 5);
  const ImageFormat fa = a.prepare({size.width, size.height, channels});
  const ImageFormat fb = b.prepare({size.width, size.height, channels});
  REQUIRE(fa == fb);
  rt_resample::Image<uint8_t> oa(fa.width, fa.height, fa.channels), ob(fb.width, fb.height, fb.channels);
  a.process(in.view(), oa.view());
  b.process(in.view(), ob.view());
  int worst = 0;
  long differing = 0;
  for (size_t i = 0; i < oa.samples().size(); ++i) {
    const int d = std::abs(int(oa.samples()[i]) - int(ob.samples()[i]));
    worst = std::max(worst, d);
    differing += d != 0;
    *beyond += d > 1;
  }
  MESSAGE(a.describe() << ": max |engine - reference| = " << worst << " LSB, " << differing << " samples differ, "
                       << *beyond << " by more than 1");
  return worst;
}
}  // namespace

// For a continuous generator the engine matches the reference to 1 LSB. A discontinuous one
// (sacht-quadratic: phi jumps by 0.04 at +-1/2) differs by much more wherever a map position lies
// within 1/512 px of a jump, because the engine stores positions on a 1/256 px grid: that is
// bounded to a small fraction of samples here and reported.
TEST_CASE("engine and reference processors agree to 1 LSB") {
  for (const char* name : {"omoms3", "keys", "sacht-quadratic"}) {
  const rt_resample::KernelDef* kernel = rt_resample::find_kernel(name);
  REQUIRE(kernel);
  const bool continuous = std::string(name) != "sacht-quadratic";
  if (!have_engine()) {
    MESSAGE("this build has no real-time engine: only the reference path is available");
    return;
  }
  // A 320x240 calibration (the bundled one is 1280x720).
  char path[] = "/tmp/qiwarp-calib-XXXXXX.yml";
  const int fd = mkstemps(path, 4);
  REQUIRE(fd >= 0);
  close(fd);
  std::ofstream(path) << "%YAML:1.0\n---\nimage_width: 320\nimage_height: 240\n"
                         "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                         "   data: [ 260., 0., 159.5, 0., 260., 119.5, 0., 0., 1. ]\n"
                         "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
                         "   data: [ -0.2, 0.04, 0.001, -0.0005, -0.003 ]\n";
  for (const char* warp : {"undistort", "rotate:7.5"})
    for (int channels : {3, 1}) {
      CAPTURE(warp);
      CAPTURE(channels);
      WarpProcessorOptions opt;
      opt.warp = WarpSpec::parse(warp);
      opt.calibration = path;
      EngineWarpProcessor engine(*kernel, opt);
      ReferenceWarpProcessor reference(*kernel, opt);
      long beyond = 0;
      const int worst = max_difference(engine, reference, {320, 240}, channels, &beyond);
      if (continuous) CHECK(worst <= 1);
      else CHECK(beyond < 320 * 240 * channels / 100);
    }
  // A calibration for another size is refused by prepare(), with both sizes in the message.
  WarpProcessorOptions opt;
  opt.calibration = path;
  EngineWarpProcessor engine(*kernel, opt);
  CHECK_THROWS_WITH_AS(engine.prepare({640, 480, 3}), doctest::Contains("320x240"), std::invalid_argument);
  std::remove(path);
  }
}
