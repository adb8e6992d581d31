// The warp processors rt-camera runs, through the FrameProcessor interface the pipeline uses:
// the real-time engine against rt_resample's double reference path on the synthetic pattern
// (undistortion and a rotation, RGB and grey).
//
// The engine samples positions rounded to a 1/256-pixel grid (rt_resample/engine/static_map.h).
// Evaluated at those positions the reference is what the engine must reproduce: <= 1 LSB for every
// kernel. At the exact positions (what rt-warp --reference computes) the 1/512-px phase rounding shows where
// this high-frequency pattern's reconstruction is steep: a few LSB at most (the first tap comes from
// the exact position, so even the discontinuous sacht-quadratic is never evaluated across its
// jump), on under 1 % of the samples.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "platform/synthetic_source.h"
#include "platform/warp_processor.h"
#include "rt_resample/kernels.h"

using namespace platform;

namespace {
struct Difference {
  int worst = 0;
  long differing = 0, beyond_one = 0;
};
Difference compare(FrameProcessor& a, FrameProcessor& b, const rt_resample::Image<uint8_t>& in) {
  const ImageFormat f{in.width(), in.height(), in.channels()};
  const ImageFormat fa = a.prepare(f), fb = b.prepare(f);
  REQUIRE(fa == fb);
  rt_resample::Image<uint8_t> oa(fa.width, fa.height, fa.channels), ob(fb.width, fb.height, fb.channels);
  a.process(in.view(), oa.view());
  b.process(in.view(), ob.view());
  Difference d;
  for (size_t i = 0; i < oa.samples().size(); ++i) {
    const int e = std::abs(int(oa.samples()[i]) - int(ob.samples()[i]));
    d.worst = std::max(d.worst, e);
    d.differing += e != 0;
    d.beyond_one += e > 1;
  }
  return d;
}
}  // namespace

TEST_CASE("engine processor vs the double reference path") {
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
  for (const char* name : {"omoms3", "keys", "sacht-quadratic"})
    for (const char* warp : {"undistort", "rotate:7.5"})
      for (int channels : {3, 1}) {
        CAPTURE(name);
        CAPTURE(warp);
        CAPTURE(channels);
        const rt_resample::KernelDef* kernel = rt_resample::find_kernel(name);
        REQUIRE(kernel);
        rt_resample::Image<uint8_t> in(320, 240, channels);
        for (int y = 0; y < 240; ++y)
          for (int x = 0; x < 320; ++x)
            for (int c = 0; c < channels; ++c) in.view().at(x, y, c) = synthetic_pattern_value(x, y, channels == 1 ? 1 : c, 5);
        WarpProcessorOptions opt;
        opt.warp = WarpSpec::parse(warp);
        opt.calibration = path;
        EngineWarpProcessor engine(*kernel, opt);
        ReferenceWarpProcessor exact(*kernel, opt);
        const Difference de = compare(engine, exact, in);
        ReferenceWarpProcessor sampled(*kernel, engine.sampled_positions(), {320, 240}, opt.border);
        const Difference ds = compare(engine, sampled, in);
        MESSAGE(engine.describe() << ": vs reference at the engine's positions max " << ds.worst << " LSB ("
                                  << ds.differing << " differ); at exact positions max " << de.worst << " LSB, "
                                  << de.beyond_one << " samples beyond 1 LSB");
        CHECK(ds.worst <= 1);
        CHECK(de.beyond_one < 320 * 240 * channels / 100);
        CHECK(de.worst <= 3);
      }
  // A calibration for another size is refused by prepare(), with both sizes in the message.
  WarpProcessorOptions opt;
  opt.calibration = path;
  EngineWarpProcessor engine(*rt_resample::default_kernel(), opt);
  CHECK_THROWS_WITH_AS(engine.prepare({640, 480, 3}), doctest::Contains("320x240"), std::invalid_argument);
  std::remove(path);
}
