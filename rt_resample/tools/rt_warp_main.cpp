// rt-warp: file in, file out resampling with the quasi-interpolating kernels (double reference
// path): rotation, translation, affine, homography, resize, lens undistortion / rectification.
#include <sys/stat.h>

#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "platform/image_file.h"
#include "rt_resample/calibration.h"
#include "rt_resample/image_convert.h"
#include "rt_resample/kernels.h"
#include "rt_resample/map_file.h"
#include "rt_resample/reference.h"
#include "rt_resample/simd_targets.h"
#include "rt_resample/warps.h"

namespace {

using namespace rt_resample;

const char kHelp[] =
    "usage: rt-warp [options] IN OUT\n"
    "       rt-warp --list-kernels | --simd-targets\n"
    "\n"
    "Resamples an image through a geometric warp with a quasi-interpolator: prefilter q, then the\n"
    "piecewise-polynomial generator phi (double precision reference path). Warps given several\n"
    "times are applied in command-line order. Files: PNG (8/16-bit), PGM/PPM (P5/P6), PFM (float32,\n"
    "unclipped), chosen by extension.\n"
    "\n"
    "Conventions: pixel centres at integers 0..W-1; y points down.\n"
    "  --kernel NAME         kernel by its JSON name (--list-kernels); default sacht-quadratic\n"
    "  --rotate DEG          turn the content DEG counter-clockwise on screen about ((W-1)/2, (H-1)/2)\n"
    "  --translate DX,DY     move the content by (+DX, +DY): out(x) = in(x - d)\n"
    "  --affine a,b,c,d,e,f  forward map [x';y'] = [a b; d e][x;y] + [c;f] (inverted by the tool)\n"
    "  --homography h1,..,h9 forward 3x3 matrix, row-major, [x' y' w'] = H [x y 1]\n"
    "  --resize WxH          output size WxH (pixel areas aligned); downscaling averages the\n"
    "                        reconstruction over each output pixel (antialiasing)\n"
    "  --no-antialias        point-sample when downscaling\n"
    "  --remap MAP           a per-pixel map like OpenCV remap (the input x and y of each output\n"
    "                        pixel): MAP.npy, numpy float32 (H, W, 2), x then y; MAP.pfm, 3-channel\n"
    "                        PFM x, y, 0; or X,Y: two single-channel .npy (H, W) / PFM files. The\n"
    "                        output has the map's size; not combinable with other warps\n"
    "  --undistort CALIB     undistort / rectify with a calibration: OpenCV FileStorage YAML, JSON\n"
    "                        or XML, ROS camera_info YAML, ROS camera_calibration INI (ost.txt);\n"
    "                        stereo: CALIB as FILE:left|right or INTRINSICS,EXTRINSICS:left|right\n"
    "  --calib CALIB         the same as --undistort\n"
    "  --model pinhole|fisheye  lens model when the file does not say (decides 4 coefficients)\n"
    "  --alpha A             new camera matrix for 0 <= A <= 1 as cv2.getOptimalNewCameraMatrix (0:\n"
    "                        only valid pixels, 1: every source pixel) or, fisheye, as\n"
    "                        cv2.fisheye.estimateNewCameraMatrixForUndistortRectify's balance;\n"
    "                        default: the file's P, else K\n"
    "  --balance B           the fisheye name of --alpha (refused for a pinhole calibration)\n"
    "  --repeat N            apply the warp N times, unclipped and unquantized in between\n"
    "  --border MODE         half-symmetric (default) | whole-symmetric | clamp | constant\n"
    "  --fill V              value outside the image with --border constant (default 0)\n"
    "  --depth 8|16          sample depth of PNG/PGM/PPM output (default: 16 for 16-bit input, else\n"
    "                        8); an integer input's range is scaled onto it; PFM output is float\n"
    "                        in the input's units\n"
    "  --quiet               no progress on stderr\n"
    "  --list-kernels        the kernels of this build\n"
    "  --simd-targets        the build architecture and the Highway SIMD targets this CPU runs\n"
    "  -h, --help            this text\n"
    "\n"
    "Exit status: 0 success, 1 bad input or failure (message on stderr), 2 usage error.\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

int print_simd_targets() {
  const auto active = active_simd_target();
  std::printf("architecture: %s\nhighway targets:", simd_architecture());
  for (const auto& t : available_simd_targets()) std::printf(" %s%s", t.c_str(), t == active ? "*" : "");
  std::printf("\n");
  return 0;
}

int list_kernels() {
  const KernelList all = all_kernels();
  if (all.count == 0) {
    std::printf("no kernels: this build has no rt_resample/generated/qi_kernels.h\n");
    return 1;
  }
  const KernelDef* def = default_kernel();
  std::printf("%-28s %6s %7s %5s %5s %5s %7s %10s %s\n", "name", "degree", "support", "order", "ifir",
              "fir", "d", "shift_gain", "admissible");
  for (const KernelDef& k : all) {
    std::printf("%-28s %6d %7d %5d %5d %5d %7.3g %10.4f %s%s\n", k.name, k.degree, k.support, k.order,
                k.ifir_taps, k.fir_taps, k.d, k.shift_gain, k.admissible ? "yes" : "no",
                &k == def ? "   (default)" : "");
  }
  return 0;
}

double parse_number(const std::string& s, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
    throw UsageError(std::string(what) + ": '" + s + "' is not a finite number");
  return v;
}

std::vector<double> parse_list(const std::string& s, std::size_t n, const char* what) {
  std::vector<double> v;
  std::size_t b = 0;
  for (;;) {
    const std::size_t e = s.find(',', b);
    v.push_back(parse_number(s.substr(b, e == std::string::npos ? std::string::npos : e - b), what));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  if (v.size() != n)
    throw UsageError(std::string(what) + " needs " + std::to_string(n) + " comma-separated numbers, got " +
                     std::to_string(v.size()));
  return v;
}

void parse_size(const std::string& s, int* w, int* h) {
  const std::size_t x = s.find('x');
  if (x == std::string::npos) throw UsageError("--resize: expected WxH, got '" + s + "'");
  auto one = [&](const std::string& t) {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (t.empty() || *end || errno) throw UsageError("--resize: '" + s + "' is not WxH");
    if (v <= 0) throw UsageError("--resize: sizes must be positive, got '" + s + "'");
    if (v > (1 << 20)) throw UsageError("--resize: size '" + s + "' is too large");
    return int(v);
  };
  *w = one(s.substr(0, x));
  *h = one(s.substr(x + 1));
  if ((long long)*w * *h > kMaxMapPixels) throw UsageError("--resize: size '" + s + "' is too large");
}

// One warp step of the chain.
struct Op {
  enum Kind { kProjective, kRotate, kResize, kUndistort, kRemap } kind;
  Projective forward;          // kProjective
  double degrees = 0;          // kRotate (centre depends on the current size)
  int width = 0, height = 0;   // kResize
  CameraModel camera;          // kUndistort
};

struct Plan {
  std::vector<Op> ops;
  CoordMap remap;  // --remap (then the only op)
  double alpha = -1;  // --alpha / --balance: < 0 keeps the calibration's P
  // For an output size, the map to the input of a w x h image, plus the box for antialiasing.
  PointMap build(int in_w, int in_h, int* out_w, int* out_h, double* box_x, double* box_y,
                 bool antialias) const {
    std::vector<PointMap> stages;
    int w = in_w, h = in_h;
    *box_x = *box_y = 0;
    for (const Op& op : ops) {
      switch (op.kind) {
        case Op::kProjective:
          stages.push_back(projective_map(op.forward, w, h));
          break;
        case Op::kRotate:
          stages.push_back(projective_map(rotation(op.degrees, 0.5 * (w - 1), 0.5 * (h - 1)), w, h));
          break;
        case Op::kResize:
          stages.push_back(resize_map(w, h, op.width, op.height));
          if (antialias && ops.size() == 1) {
            const double sx = double(w) / op.width, sy = double(h) / op.height;
            *box_x = sx > 1 ? sx : 0;
            *box_y = sy > 1 ? sy : 0;
          }
          w = op.width;
          h = op.height;
          break;
        case Op::kRemap:
          stages.push_back([this](Point2 p) -> Point2 {
            const std::size_t i = std::size_t(p.y) * remap.width + std::size_t(p.x);
            return {remap.x[i], remap.y[i]};
          });
          w = remap.width;
          h = remap.height;
          break;
        case Op::kUndistort:
          if (op.camera.width && op.camera.height && (op.camera.width != w || op.camera.height != h))
            throw std::runtime_error("the calibration is for " + std::to_string(op.camera.width) + "x" +
                                     std::to_string(op.camera.height) + " images, this one is " +
                                     std::to_string(w) + "x" + std::to_string(h));
          if (alpha >= 0) {
            CameraModel cam = op.camera;  // a file without an image size is taken to be for this one
            if (!cam.width || !cam.height) cam.width = w, cam.height = h;
            stages.push_back(undistort_rectify_map(with_alpha(cam, alpha)));
          } else {
            stages.push_back(undistort_rectify_map(op.camera));
          }
          break;
      }
    }
    *out_w = w;
    *out_h = h;
    // Output -> input: the last stage first.
    return [stages](Point2 p) {
      for (auto it = stages.rbegin(); it != stages.rend(); ++it) {
        if (p.x == kOutsideCoordinate && p.y == kOutsideCoordinate) break;
        p = (*it)(p);
      }
      return p;
    };
  }
};

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) throw UsageError("missing IN and OUT (see --help)");
  std::string kernel_name, calib_arg;
  std::optional<LensModel> model;
  std::optional<std::string> alpha_option;  // "--alpha" or "--balance"
  Plan plan;
  int repeat = 1, depth = 0;
  bool quiet = false, antialias = true;
  BorderSpec border;
  bool fill_given = false;
  std::vector<std::string> files;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(kHelp, stdout);
      return 0;
    } else if (a == "--list-kernels") {
      return list_kernels();
    } else if (a == "--simd-targets") {
      return print_simd_targets();
    } else if (a == "--kernel") {
      kernel_name = value();
    } else if (a == "--rotate") {
      Op op{Op::kRotate, {}, parse_number(value(), "--rotate"), 0, 0, {}};
      plan.ops.push_back(op);
    } else if (a == "--translate") {
      const auto v = parse_list(value(), 2, "--translate");
      plan.ops.push_back({Op::kProjective, translation(v[0], v[1]), 0, 0, 0, {}});
    } else if (a == "--affine") {
      const auto v = parse_list(value(), 6, "--affine");
      plan.ops.push_back({Op::kProjective, affine(v[0], v[1], v[2], v[3], v[4], v[5]), 0, 0, 0, {}});
    } else if (a == "--homography") {
      const auto v = parse_list(value(), 9, "--homography");
      std::array<double, 9> h;
      for (int k = 0; k < 9; ++k) h[k] = v[k];
      plan.ops.push_back({Op::kProjective, homography(h), 0, 0, 0, {}});
    } else if (a == "--resize") {
      Op op{Op::kResize, {}, 0, 0, 0, {}};
      parse_size(value(), &op.width, &op.height);
      plan.ops.push_back(op);
    } else if (a == "--remap") {
      plan.remap = read_map_file(value());  // .npy (H, W, 2), PFM x y 0, or X,Y
      validate_map(plan.remap);  // non-finite coordinates are refused here
      plan.ops.push_back({Op::kRemap, {}, 0, 0, 0, {}});
    } else if (a == "--undistort" || a == "--calib") {
      if (!calib_arg.empty()) throw UsageError("--undistort / --calib given twice");
      calib_arg = value();
      plan.ops.push_back({Op::kUndistort, {}, 0, 0, 0, {}});
    } else if (a == "--alpha" || a == "--balance") {
      if (alpha_option) throw UsageError(a + ": --alpha / --balance given twice");
      alpha_option = a;
      plan.alpha = parse_number(value(), a.c_str());
      if (plan.alpha < 0 || plan.alpha > 1) throw UsageError(a + ": expected a number from 0 to 1, got '" + args[i] + "'");
    } else if (a == "--model") {
      const std::string& m = value();
      if (m == "pinhole") model = LensModel::kPinhole;
      else if (m == "fisheye") model = LensModel::kFisheye;
      else throw UsageError("--model: expected pinhole or fisheye, got '" + m + "'");
    } else if (a == "--repeat") {
      const double n = parse_number(value(), "--repeat");
      if (n < 1 || n > 100000 || n != std::floor(n)) throw UsageError("--repeat: expected an integer 1..100000");
      repeat = int(n);
    } else if (a == "--border") {
      if (!parse_border(value().c_str(), &border.mode))
        throw UsageError("--border: expected half-symmetric, whole-symmetric, clamp or constant, got '" + args[i] + "'");
    } else if (a == "--fill") {
      border.fill = parse_number(value(), "--fill");
      fill_given = true;
    } else if (a == "--depth") {
      const std::string& d = value();
      if (d != "8" && d != "16") throw UsageError("--depth: expected 8 or 16");
      depth = std::atoi(d.c_str());
    } else if (a == "--no-antialias") {
      antialias = false;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit((unsigned char)a[1]) || a[1] == '.'))) {
      throw UsageError("unknown option '" + a + "' (see --help)");
    } else {
      files.push_back(a);
    }
  }
  if (files.size() != 2) throw UsageError("expected IN and OUT, got " + std::to_string(files.size()) + " file argument(s)");
  if (fill_given && border.mode != Border::kConstant) throw UsageError("--fill only applies with --border constant");
  if (model && calib_arg.empty()) throw UsageError("--model only applies with --undistort");
  if (alpha_option && calib_arg.empty()) throw UsageError(*alpha_option + " only applies with --undistort");
  for (const Op& op : plan.ops)
    if (op.kind == Op::kRemap && plan.ops.size() > 1)
      throw UsageError("--remap cannot be combined with other warps (apply them in separate runs)");
  const std::string &in_path = files[0], &out_path = files[1];
  platform::file_format_for(out_path);  // fail before any work on an unknown output extension
  if (same_file(in_path, out_path)) throw UsageError("OUT is the same file as IN: refusing to overwrite the input");

  const KernelDef* kernel = kernel_name.empty() ? default_kernel() : find_kernel(kernel_name);
  if (!kernel) {
    throw UsageError(kernel_name.empty() ? "this build has no kernels" : "unknown kernel '" + kernel_name +
                                                                              "'; known: " + kernel_names());
  }
  auto log = [&](const char* fmt, auto... v) {
    if (!quiet) std::fprintf(stderr, fmt, v...);
  };

  if (!calib_arg.empty()) {
    CalibrationRequest req;
    std::string path;
    split_calibration_argument(calib_arg, &path, &req.side);
    req.model = model;
    Calibration cal = read_calibration(path, req);
    for (const auto& note : cal.notes) std::fprintf(stderr, "rt-warp: note: %s\n", note.c_str());
    if (alpha_option && *alpha_option == "--balance" && cal.camera.model != LensModel::kFisheye)
      throw UsageError("--balance is the fisheye name of --alpha and " + path + " is a pinhole calibration: use --alpha");
    for (Op& op : plan.ops)
      if (op.kind == Op::kUndistort) op.camera = cal.camera;
    log("rt-warp: calibration %s: %s, %zu coefficients\n", path.c_str(), lens_model_name(cal.camera.model),
        cal.camera.distortion.size());
  }

  auto t0 = std::chrono::steady_clock::now();
  const platform::ImageFile in = platform::read_image(in_path);
  Image<double> img;
  switch (in.format) {
    case platform::SampleFormat::kU8: img = convert_image<double>(in.u8.view()); break;
    case platform::SampleFormat::kU16: img = convert_image<double>(in.u16.view()); break;
    case platform::SampleFormat::kF32: img = convert_image<double>(in.f32.view()); break;
  }
  for (double v : img.samples())
    if (!std::isfinite(v)) throw std::runtime_error(in_path + ": contains non-finite samples");
  log("rt-warp: read %s: %dx%d, %d channel(s) (%.3f s)\n", in_path.c_str(), img.width(), img.height(),
      img.channels(), seconds_since(t0));
  log("rt-warp: kernel %s, border %s\n", kernel->name, border_name(border.mode));
  if (plan.ops.empty()) log("rt-warp: no warp given: identity (the reconstruction at the samples)\n");
  bool antialias_note = false;
  for (const Op& op : plan.ops)
    if (op.kind == Op::kResize && plan.ops.size() > 1) antialias_note = true;
  if (antialias_note && antialias)
    std::fprintf(stderr, "rt-warp: note: --resize combined with other warps is point-sampled (no antialiasing)\n");

  CoordMap map;
  int map_in_w = -1, map_in_h = -1;
  double box_x = 0, box_y = 0;
  for (int step = 0; step < repeat; ++step) {
    auto ts = std::chrono::steady_clock::now();
    if (img.width() != map_in_w || img.height() != map_in_h) {
      int ow, oh;
      const PointMap f = plan.build(img.width(), img.height(), &ow, &oh, &box_x, &box_y, antialias);
      map = sample_map(ow, oh, f);
      map_in_w = img.width();
      map_in_h = img.height();
      log("rt-warp: map %dx%d -> %dx%d (%.3f s)\n", map_in_w, map_in_h, ow, oh, seconds_since(ts));
      ts = std::chrono::steady_clock::now();
    }
    Image<double> coeffs = img;
    reference::prefilter(coeffs.view(), *kernel, border);
    const double t_pre = seconds_since(ts);
    Image<double> out(map.width, map.height, img.channels());
    if (box_x > 0 || box_y > 0) {
      reference::resample_box(coeffs.view(), map, box_x, box_y, *kernel, border, out.view());
    } else {
      reference::resample(coeffs.view(), map, *kernel, border, out.view());
    }
    img = std::move(out);
    log("rt-warp: step %d/%d: prefilter %.3f s, reconstruction %.3f s\n", step + 1, repeat, t_pre,
        seconds_since(ts) - t_pre);
  }

  t0 = std::chrono::steady_clock::now();
  const int out_depth = depth ? depth : in.format == platform::SampleFormat::kU16 ? 16 : 8;
  const bool pfm = platform::file_format_for(out_path) == platform::FileFormat::kPfm;
  if (pfm) {
    platform::write_image(out_path, convert_image<float>(ImageView<const double>(img.view())).view());
  } else {
    // Integer output: an integer input's range (its maxval) maps onto the output's; float input is
    // taken as already in the output's units.
    const double out_max = out_depth == 16 ? 65535.0 : 255.0;
    if (in.format != platform::SampleFormat::kF32 && in.max_value != out_max) {
      const double scale = out_max / in.max_value;
      for (double& v : img.samples()) v *= scale;
      log("rt-warp: samples scaled by %g (input range 0..%d, output 0..%g)\n", scale, in.max_value, out_max);
    }
  }
  if (pfm) {
  } else if (out_depth == 16) {
    platform::write_image(out_path, convert_image<uint16_t>(ImageView<const double>(img.view())).view());
  } else {
    platform::write_image(out_path, convert_image<uint8_t>(ImageView<const double>(img.view())).view());
  }
  log("rt-warp: wrote %s: %dx%d (%.3f s)\n", out_path.c_str(), img.width(), img.height(), seconds_since(t0));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "rt-warp: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rt-warp: error: %s\n", e.what());
    return 1;
  }
}
