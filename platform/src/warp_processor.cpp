#include "platform/warp_processor.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>

#include "rt_resample/calibration.h"
#include "rt_resample/camera_model.h"
#include "rt_resample/image.h"
#include "rt_resample/reference.h"
#include "rt_resample/warps.h"
#include "bundled_calibration.h"

#ifdef QIWARP_HAVE_ENGINE
#include "rt_resample/engine/resampler.h"
#include "rt_resample/engine/static_map.h"
#endif

#ifndef QIWARP_PLATFORM_DATA_DIR
#define QIWARP_PLATFORM_DATA_DIR ""
#endif

namespace platform {

namespace {
std::string shortest(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::vector<double> parse_numbers(const std::string& s, const std::string& what) {
  std::vector<double> out;
  std::stringstream in(s);
  for (std::string tok; std::getline(in, tok, ',');) {
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (tok.empty() || *end != '\0' || !std::isfinite(v))
      throw std::invalid_argument("--warp " + what + ": '" + tok + "' is not a number");
    out.push_back(v);
  }
  return out;
}
}  // namespace

WarpSpec WarpSpec::parse(const std::string& text) {
  WarpSpec w;
  w.text = text;
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string args = colon == std::string::npos ? "" : text.substr(colon + 1);
  auto need = [&](size_t n) {
    w.params = parse_numbers(args, kind);
    if (w.params.size() != n)
      throw std::invalid_argument("--warp " + kind + " takes " + std::to_string(n) + " number(s), got " +
                                  std::to_string(w.params.size()));
  };
  if (kind == "undistort" || kind == "rectify") {
    if (!args.empty()) throw std::invalid_argument("--warp undistort takes no arguments (use --calib)");
    w.kind = Kind::kUndistort;
  } else if (kind == "rotate") {
    need(1);
    w.kind = Kind::kProjective;
  } else if (kind == "translate") {
    need(2);
    w.kind = Kind::kProjective;
  } else if (kind == "affine") {
    need(6);
    w.kind = Kind::kProjective;
  } else if (kind == "homography") {
    need(9);
    w.kind = Kind::kProjective;
  } else if (kind == "resize") {
    const auto s = parse_size(args);
    if (!s) throw std::invalid_argument("--warp resize:WxH: '" + args + "' is not a size");
    w.kind = Kind::kResize;
    w.resize_to = *s;
  } else {
    throw std::invalid_argument("unknown --warp '" + text +
                                "' (undistort, rotate:DEG, translate:DX,DY, affine:A,B,C,D,E,F, "
                                "homography:H1,...,H9, resize:WxH)");
  }
  if (kind == "rotate" || kind == "translate" || kind == "affine" || kind == "homography") w.text = text;
  return w;
}

std::string bundled_calibration_path() {
  const std::string p = std::string(QIWARP_PLATFORM_DATA_DIR) + "/synthetic-1280x720.yml";
  struct stat st{};
  return (*QIWARP_PLATFORM_DATA_DIR && stat(p.c_str(), &st) == 0) ? p : std::string();
}

rt_resample::CoordMap build_warp_map(const WarpSpec& warp, const std::string& calibration, Size input,
                                     std::string* description, const UndistortOptions& undistort) {
  using namespace rt_resample;
  std::string desc;
  CoordMap map;
  switch (warp.kind) {
    case WarpSpec::Kind::kUndistort: {
      std::string path;
      StereoSide side = StereoSide::kNone;
      CalibrationRequest req;
      req.model = undistort.model;
      Calibration cal;
      if (calibration.empty()) {
        path = kBundledCalibrationName;
        cal = parse_calibration(kBundledCalibrationText, path, req);
      } else {
        split_calibration_argument(calibration, &path, &side);
        req.side = side;
        cal = read_calibration(path, req);
      }
      CameraModel& cam = cal.camera;
      if (cam.width > 0 && cam.height > 0 && (cam.width != input.width || cam.height != input.height))
        throw std::invalid_argument("the calibration " + path + " is for " + std::to_string(cam.width) + "x" +
                                    std::to_string(cam.height) + " images but the stream is " + to_string(input) +
                                    ": capture at --size " + std::to_string(cam.width) + "x" +
                                    std::to_string(cam.height) + " or give a calibration made at " +
                                    to_string(input));
      if (undistort.alpha >= 0) {
        // A file without an image size is taken to be for the stream's size (checked above otherwise).
        if (cam.width <= 0 || cam.height <= 0) cam.width = input.width, cam.height = input.height;
        cam = with_alpha(cam, undistort.alpha);
      }
      map = sample_map(input.width, input.height, undistort_rectify_map(cam));
      desc = std::string("undistort (") + path + ", " + lens_model_name(cam.model) + " " +
             std::to_string(cam.distortion.size()) + " coefficients" +
             (undistort.alpha >= 0 ? ", alpha " + shortest(undistort.alpha) : std::string()) + ")";
      break;
    }
    case WarpSpec::Kind::kProjective: {
      const auto& p = warp.params;
      const std::string kind = warp.text.substr(0, warp.text.find(':'));
      Projective t;
      if (kind == "rotate") t = rotation(p[0], (input.width - 1) / 2.0, (input.height - 1) / 2.0);
      else if (kind == "translate") t = translation(p[0], p[1]);
      else if (kind == "affine") t = affine(p[0], p[1], p[2], p[3], p[4], p[5]);
      else {
        std::array<double, 9> h{};
        for (int i = 0; i < 9; ++i) h[size_t(i)] = p[size_t(i)];
        t = homography(h);
      }
      map = sample_map(input.width, input.height, projective_map(t, input.width, input.height));
      desc = warp.text;
      break;
    }
    case WarpSpec::Kind::kResize:
      map = sample_map(warp.resize_to.width, warp.resize_to.height,
                       resize_map(input.width, input.height, warp.resize_to.width, warp.resize_to.height));
      desc = "resize to " + to_string(warp.resize_to);
      break;
  }
  if (description) *description = desc;
  return map;
}


ReferenceWarpProcessor::ReferenceWarpProcessor(const rt_resample::KernelDef& kernel, WarpProcessorOptions options)
    : kernel_(kernel), options_(std::move(options)) {}

ReferenceWarpProcessor::ReferenceWarpProcessor(const rt_resample::KernelDef& kernel, rt_resample::CoordMap map,
                                               Size input, rt_resample::BorderSpec border)
    : kernel_(kernel), fixed_input_(input), map_(std::move(map)), description_("given map") {
  options_.border = border;
}

bool ReferenceWarpProcessor::accepts(rt_resample::engine::PixelFormat f) const {
  using E = rt_resample::engine::PixelFormat;
  return f == E::kGray8 || f == E::kRgb24 || f == E::kBgr24;
}

FrameFormat ReferenceWarpProcessor::prepare(const FrameFormat& frame) {
  if (!accepts(frame.format))
    throw std::invalid_argument(std::string("the reference processor takes gray8, rgb24 or bgr24 frames, not ") +
                                rt_resample::engine::pixel_format_name(frame.format));
  const ImageFormat input = image_format_of(frame);
  const Size size{input.width, input.height};
  if (fixed_input_) {
    if (*fixed_input_ != size)
      throw std::invalid_argument("the map was made for " + to_string(*fixed_input_) + " input, not " + to_string(size));
  } else {
    map_ = build_warp_map(options_.warp, options_.calibration, size, &description_, options_.undistort);
  }
  in_ = input;
  out_ = {map_.width, map_.height, input.channels};
  out_frame_ = {frame.format, map_.width, map_.height, frame.range};
  return out_frame_;
}

void ReferenceWarpProcessor::process(const rt_resample::engine::ConstFrameView& in_frame,
                                     const rt_resample::engine::FrameView& out_frame) {
  const rt_resample::ImageView<const uint8_t> in = image_of(in_frame);
  rt_resample::ImageView<uint8_t> out;
  {
    const rt_resample::ImageView<const uint8_t> o = image_of(rt_resample::engine::as_const(out_frame));
    out = {out_frame.plane[0], o.width, o.height, o.channels, o.row_stride, o.pixel_stride, o.channel_stride};
  }
  rt_resample::Image<double> coeffs(in_.width, in_.height, in_.channels);
  auto cv = coeffs.view();
  for (int y = 0; y < in_.height; ++y)
    for (int x = 0; x < in_.width; ++x)
      for (int c = 0; c < in_.channels; ++c) cv.at(x, y, c) = in.at(x, y, c);
  rt_resample::reference::prefilter(cv, kernel_, options_.border);
  rt_resample::Image<double> result(out_.width, out_.height, out_.channels);
  rt_resample::reference::resample(coeffs.view(), map_, kernel_, options_.border, result.view());
  const auto rv = result.view();
  for (int y = 0; y < out_.height; ++y)
    for (int x = 0; x < out_.width; ++x)
      for (int c = 0; c < out_.channels; ++c) {
        const double v = std::nearbyint(rv.at(x, y, c));  // round half to even, as the engine
        out.at(x, y, c) = uint8_t(v < 0 ? 0 : v > 255 ? 255 : v);
      }
}

std::string ReferenceWarpProcessor::describe() const {
  return description_ + ", " + kernel_.name + ", reference path (double precision)";
}

#ifdef QIWARP_HAVE_ENGINE
bool have_engine() { return true; }
struct EngineWarpProcessor::Impl {
  std::unique_ptr<rt_resample::engine::Resampler> resampler;
};
#else
bool have_engine() { return false; }
struct EngineWarpProcessor::Impl {};
#endif

EngineWarpProcessor::EngineWarpProcessor(const rt_resample::KernelDef& kernel, WarpProcessorOptions options)
    : kernel_(kernel), options_(std::move(options)), impl_(std::make_unique<Impl>()) {}

EngineWarpProcessor::EngineWarpProcessor(const rt_resample::KernelDef& kernel, rt_resample::CoordMap map,
                                         Size input, rt_resample::BorderSpec border, int threads)
    : kernel_(kernel), fixed_input_(input), map_(std::move(map)), description_("given map"),
      impl_(std::make_unique<Impl>()) {
  options_.border = border;
  options_.threads = threads;
}

EngineWarpProcessor::~EngineWarpProcessor() = default;

bool EngineWarpProcessor::accepts(rt_resample::engine::PixelFormat) const { return have_engine(); }

FrameFormat EngineWarpProcessor::prepare(const FrameFormat& input) {
  const Size size{input.width, input.height};
  if (fixed_input_) {
    if (*fixed_input_ != size)
      throw std::invalid_argument("the map was made for " + to_string(*fixed_input_) + " input, not " + to_string(size));
  } else {
    map_ = build_warp_map(options_.warp, options_.calibration, size, &description_, options_.undistort);
  }
#ifdef QIWARP_HAVE_ENGINE
  using namespace rt_resample::engine;
  ResamplerOptions opt;
  opt.border = options_.border;
  opt.threads = options_.threads;
  opt.arithmetic = options_.arithmetic;
  impl_->resampler = std::make_unique<Resampler>(kernel_, input.format, input.width, input.height, map_, opt);
  return {input.format, map_.width, map_.height, input.range};
#else
  throw std::invalid_argument("this build has no real-time engine");
#endif
}

void EngineWarpProcessor::process(const rt_resample::engine::ConstFrameView& in, const rt_resample::engine::FrameView& out) {
#ifdef QIWARP_HAVE_ENGINE
  impl_->resampler->process(in, out);
#else
  (void)in;
  (void)out;
#endif
}

rt_resample::CoordMap EngineWarpProcessor::sampled_positions() const {
#ifdef QIWARP_HAVE_ENGINE
  using namespace rt_resample::engine;
  const int w = impl_->resampler->in_width(), h = impl_->resampler->in_height();
  return StaticMap(map_, kernel_.support, plane_layout_for(w, h, kernel_.support, &map_), options_.border)
      .quantized_positions();
#else
  return map_;
#endif
}

std::string EngineWarpProcessor::describe() const {
#ifdef QIWARP_HAVE_ENGINE
  if (impl_->resampler) return description_ + ", engine " + impl_->resampler->describe();
#endif
  return description_ + ", " + kernel_.name + ", engine";
}

std::unique_ptr<FrameProcessor> make_warp_processor(const rt_resample::KernelDef& kernel, WarpProcessorOptions options,
                                                    bool force_reference) {
  if (have_engine() && !force_reference) return std::make_unique<EngineWarpProcessor>(kernel, std::move(options));
  return std::make_unique<ReferenceWarpProcessor>(kernel, std::move(options));
}

}  // namespace platform
