// The warp the live pipeline applies (undistortion from a calibration file by default, or a
// projective warp / resize given on the command line) and the processors that apply it:
// - EngineWarpProcessor: rt_resample's real-time engine (Highway SIMD, fixed point, static map),
//   no allocation per frame. Built when the engine is part of this build.
// - ReferenceWarpProcessor: rt_resample's double-precision reference path (prefilter q, then the
//   tensor-product reconstruction with phi), rounded to 8 bits: the offline truth the engine is
//   checked against; slow, allocates per frame.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "platform/frame_processor.h"
#include "platform/pixel_format.h"
#include "rt_resample/border.h"
#include "rt_resample/camera_model.h"
#include "rt_resample/coord_map.h"
#include "rt_resample/engine/resampler.h"
#include "rt_resample/kernel_def.h"

namespace platform {

// A warp as rt-camera's --warp spells it:
//   undistort                  the calibration's undistortion (+ rectification when it has R/P)
//   rotate:DEG                 about the image centre, counter-clockwise on screen
//   translate:DX,DY
//   affine:A,B,C,D,E,F         [x' y'] = [A B; D E] [x y] + [C F]
//   homography:H1,...,H9       row-major, forward (input -> output)
//   resize:WxH                 to another size
struct WarpSpec {
  enum class Kind { kUndistort, kProjective, kResize } kind = Kind::kUndistort;
  std::string text = "undistort";
  std::vector<double> params;  // the numbers after ':'
  Size resize_to;
  // Throws std::invalid_argument with what is wrong.
  static WarpSpec parse(const std::string& text);
};

// How an undistortion reads its calibration and picks its new camera matrix.
struct UndistortOptions {
  std::optional<rt_resample::LensModel> model;  // decides a 4-coefficient vector the file leaves open
  double alpha = -1.0;  // < 0: the file's P, else K; 0..1: rt_resample::with_alpha (OpenCV's alpha)
};

// The map for input frames of `input` size: output pixel -> input position, and its output size.
// Undistortion needs `calibration` (a path, optionally ":left"/":right"); its image size must equal
// `input`, otherwise std::invalid_argument says both sizes and what to change.
rt_resample::CoordMap build_warp_map(const WarpSpec& warp, const std::string& calibration, Size input,
                                     std::string* description, const UndistortOptions& undistort = {});

// rt-camera's default calibration (used when --calib is not given) is compiled in from
// platform/data/synthetic-1280x720.yml: 1280x720 pinhole with 5-coefficient distortion. This is
// the path of that source file (for tests and docs); empty when the source tree is gone.
std::string bundled_calibration_path();

struct WarpProcessorOptions {
  WarpSpec warp;
  std::string calibration;   // path[:left|right]; empty: the compiled-in bundled calibration
  UndistortOptions undistort;
  rt_resample::BorderSpec border{rt_resample::Border::kConstant, 0.0};
  int threads = 1;           // engine worker threads
  rt_resample::engine::Arithmetic arithmetic = rt_resample::engine::Arithmetic::kAuto;  // engine only
};

class ReferenceWarpProcessor : public FrameProcessor {
 public:
  ReferenceWarpProcessor(const rt_resample::KernelDef& kernel, WarpProcessorOptions options);
  // Uses a prepared map directly (tests, the vm check).
  ReferenceWarpProcessor(const rt_resample::KernelDef& kernel, rt_resample::CoordMap map, Size input,
                         rt_resample::BorderSpec border);
  using FrameProcessor::prepare;
  using FrameProcessor::process;
  // Interleaved 8-bit frames only (kGray8, kRgb24, kBgr24): the pipeline gives it RGB24 / GREY
  // decoded by FrameDecoder's RGB path (the slow truth path stays in RGB).
  bool accepts(rt_resample::engine::PixelFormat format) const override;
  FrameFormat prepare(const FrameFormat& input) override;
  void process(const rt_resample::engine::ConstFrameView& in, const rt_resample::engine::FrameView& out) override;
  std::string describe() const override;

 private:
  const rt_resample::KernelDef& kernel_;
  WarpProcessorOptions options_;
  std::optional<Size> fixed_input_;
  rt_resample::CoordMap map_;
  std::string description_;
  ImageFormat in_, out_;
  FrameFormat out_frame_;
};

// True when this build has rt_resample's real-time engine.
bool have_engine();

class EngineWarpProcessor : public FrameProcessor {
 public:
  EngineWarpProcessor(const rt_resample::KernelDef& kernel, WarpProcessorOptions options);
  EngineWarpProcessor(const rt_resample::KernelDef& kernel, rt_resample::CoordMap map, Size input,
                      rt_resample::BorderSpec border, int threads = 1);
  ~EngineWarpProcessor() override;
  using FrameProcessor::prepare;
  using FrameProcessor::process;
  // Every format the engine warps (rt_resample/engine/pixel_format.h), YUV chroma on its own grid.
  bool accepts(rt_resample::engine::PixelFormat format) const override;
  FrameFormat prepare(const FrameFormat& input) override;
  // After prepare(): the map as the engine samples it (positions rounded to its 1/256-pixel grid).
  // The reference path evaluated there is what the engine must reproduce to 1 LSB.
  rt_resample::CoordMap sampled_positions() const;
  const rt_resample::CoordMap& map() const { return map_; }
  void process(const rt_resample::engine::ConstFrameView& in, const rt_resample::engine::FrameView& out) override;
  std::string describe() const override;

 private:
  struct Impl;
  const rt_resample::KernelDef& kernel_;
  WarpProcessorOptions options_;
  std::optional<Size> fixed_input_;
  rt_resample::CoordMap map_;
  std::string description_;
  std::unique_ptr<Impl> impl_;
};

// The best processor this build has: the engine when present, else the reference path.
std::unique_ptr<FrameProcessor> make_warp_processor(const rt_resample::KernelDef& kernel,
                                                    WarpProcessorOptions options, bool force_reference = false);

}  // namespace platform
