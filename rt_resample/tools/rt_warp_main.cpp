// rt-warp: file in, file out resampling with the quasi-interpolating kernels: rotation,
// translation, affine, homography, resize, remap, lens undistortion / rectification. By default on
// the real-time engine's float path (rt_warp_engine.h, threads); --reference selects the double
// precision reference path (and antialiased downscaling always runs there).
#include <sys/stat.h>

#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "platform/image_file.h"
#include "rt_resample/atomic_output.h"
#include "rt_resample/calibration.h"
#include "rt_resample/cli.h"
#include "rt_resample/image_convert.h"
#include "rt_resample/kernels.h"
#include "rt_resample/map_file.h"
#include "rt_resample/reference.h"
#include "rt_resample/simd_targets.h"
#include "rt_resample/warps.h"
#include "rt_warp_engine.h"

namespace {

using namespace rt_resample;
namespace cli = rt_resample::cli;

const char kAbout[] =
    "Resamples an image through a geometric warp with a quasi-interpolator: prefilter q, then the\n"
    "piecewise-polynomial generator phi. Runs on the real-time engine (float32, SIMD, --threads;\n"
    "positions rounded to 1/256 pixel) unless --reference selects the double precision reference\n"
    "path; antialiased downscaling (--resize to a smaller size) is not a point map and always runs\n"
    "on the reference path. Warps given several times are applied in command-line order. Files:\n"
    "PNG (8/16-bit), JPEG (8-bit gray/RGB), PGM/PPM (P5/P6), PFM (float32, unclipped), written by\n"
    "extension, read by content.\n"
    "\n"
    "Conventions: pixel centres at integers 0..W-1; y points down.";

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
  try {
    return cli::parse_number(s);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string(what) + ": " + e.what());
  }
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
    // Output -> input: the last stage first (a single stage as it is: one call less per pixel).
    if (stages.size() == 1) return stages[0];
    return [stages](Point2 p) {
      for (auto it = stages.rbegin(); it != stages.rend(); ++it) {
        if (p.x == kOutsideCoordinate && p.y == kOutsideCoordinate) break;
        p = (*it)(p);
      }
      return p;
    };
  }
};

unsigned default_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n ? n : 1;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The result of the warp, in the sample type it is written as.
struct Output {
  int depth = 8;     // PNG/PNM/JPEG sample depth
  bool pfm = false;  // float32 output (unclipped, the input's units)
  int width = 0, height = 0;
  Image<uint8_t> u8;
  Image<uint16_t> u16;
  Image<float> f32;
};

// Integer output: an integer input's range (its maxval) maps onto the output's; float input is
// taken as already in the output's units. The factor applied to the samples (1: none).
template <typename Log>
double output_scale(const platform::ImageFile& in, const Output& out, const Log& log) {
  if (out.pfm || in.format == platform::SampleFormat::kF32) return 1.0;
  const double out_max = out.depth == 16 ? 65535.0 : 255.0;
  if (in.max_value == out_max) return 1.0;
  const double scale = out_max / in.max_value;
  log("rt-warp: samples scaled by %g (input range 0..%d, output 0..%g)\n", scale, in.max_value, out_max);
  return scale;
}

// The double precision reference path: prefilter and reconstruction in double, rounded once at
// the end (the published quality numbers, --reference).
template <typename Log>
void run_reference(platform::ImageFile in, const Plan& plan, const KernelDef& kernel, const BorderSpec& border,
                   int repeat, bool antialias, const Log& log, Output* out) {
  const double scale = output_scale(in, *out, log);
  Image<double> img;
  switch (in.format) {
    case platform::SampleFormat::kU8: img = convert_image<double>(in.u8.view()); break;
    case platform::SampleFormat::kU16: img = convert_image<double>(in.u16.view()); break;
    case platform::SampleFormat::kF32: img = convert_image<double>(in.f32.view()); break;
  }
  in = platform::ImageFile();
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
    reference::prefilter(coeffs.view(), kernel, border);
    const double t_pre = seconds_since(ts);
    Image<double> next(map.width, map.height, img.channels());
    if (box_x > 0 || box_y > 0) {
      reference::resample_box(coeffs.view(), map, box_x, box_y, kernel, border, next.view());
    } else {
      reference::resample(coeffs.view(), map, kernel, border, next.view());
    }
    img = std::move(next);
    log("rt-warp: step %d/%d: prefilter %.3f s, reconstruction %.3f s\n", step + 1, repeat, t_pre,
        seconds_since(ts) - t_pre);
  }
  out->width = img.width();
  out->height = img.height();
  if (out->pfm) {
    out->f32 = convert_image<float>(ImageView<const double>(img.view()));
    return;
  }
  if (scale != 1.0)
    for (double& v : img.samples()) v *= scale;
  if (out->depth == 16) out->u16 = convert_image<uint16_t>(ImageView<const double>(img.view()));
  else out->u8 = convert_image<uint8_t>(ImageView<const double>(img.view()));
}

// The real-time engine's float path (rt_warp_engine.h): float32 prefilter and gather at positions
// rounded to 1/256 pixel; between --repeat steps the float planes as they are (unclipped); at the
// end rounded (half to even) and saturated to the output depth, or float32 for PFM.
// eng: prepared for prepared_w x prepared_h (or -1: not prepared), planned output ow x oh.
template <typename Log>
void run_engine(platform::ImageFile in, const Plan& plan, rt_warp::EngineWarp& eng, int prepared_w, int prepared_h,
                int ow, int oh, int repeat, const Log& log, Output* out) {
  const float scale = float(output_scale(in, *out, log));
  const int nc = in.channels();
  int w = in.width(), h = in.height();
  std::vector<float> cur, next;  // planar float images between steps
  int map_w = prepared_w, map_h = prepared_h;
  for (int step = 0; step < repeat; ++step) {
    auto ts = std::chrono::steady_clock::now();
    if (w != map_w || h != map_h) {
      double bx, by;
      PointMap f = plan.build(w, h, &ow, &oh, &bx, &by, false);
      eng.prepare(w, h, ow, oh, std::move(f), repeat > 1);
      map_w = w, map_h = h;
    }
    // Channel sources: the decoded image (planar copies per channel), then the float planes.
    eng.prefilter(nc, [&](int c, int, rt_warp::AlignedArray<uint8_t>* buf) {
      engine::ChannelSource src;
      if (step > 0) {
        src.base = reinterpret_cast<const uint8_t*>(cur.data() + std::size_t(c) * w * h);
        src.row_stride = std::ptrdiff_t(w) * 4;
        src.step = src.bytes = 4;
        return src;
      }
      const int bytes = in.format == platform::SampleFormat::kU8 ? 1 : in.format == platform::SampleFormat::kU16 ? 2 : 4;
      const uint8_t* data = bytes == 1 ? in.u8.samples().data()
                            : bytes == 2 ? reinterpret_cast<const uint8_t*>(in.u16.samples().data())
                                         : reinterpret_cast<const uint8_t*>(in.f32.samples().data());
      src.bytes = bytes;
      src.step = bytes;
      src.row_stride = std::ptrdiff_t(w) * bytes;
      if (nc == 1) {
        src.base = data;
        return src;
      }
      if (buf->size() < std::size_t(w) * h * bytes) buf->reset(std::size_t(w) * h * bytes);
      uint8_t* dst = buf->get();
      if (bytes == 1) {
        const int offset = c;
        for (int y = 0; y < h; ++y) {
          uint8_t* d = dst + std::size_t(y) * w;
          engine::unpack_row(data + std::size_t(y) * w * nc, nc, &offset, 1, w, &d);
        }
      } else {
        const std::size_t n = std::size_t(w) * h;
        for (std::size_t i = 0; i < n; ++i) std::memcpy(dst + i * bytes, data + (i * nc + c) * bytes, bytes);
      }
      src.base = dst;
      return src;
    });
    const double t_pre = seconds_since(ts);
    const bool last = step + 1 == repeat;
    // The coefficient planes hold everything from here: the decoded image's memory becomes the
    // output when it has the output's size and type (no second 36 MB buffer for a 12 MP photo).
    if (step == 0 && last && !out->pfm && ow == w && oh == h) {
      if (out->depth == 8 && in.format == platform::SampleFormat::kU8) out->u8 = std::move(in.u8);
      if (out->depth == 16 && in.format == platform::SampleFormat::kU16) out->u16 = std::move(in.u16);
    }
    if (step == 0) in = platform::ImageFile();
    const std::size_t plane = std::size_t(ow) * oh;
    std::function<void(int, float* const*, int)> sink;
    if (!last) {
      next.swap(cur);  // the previous step's image is in the planes now: reuse its memory
      next.resize(plane * nc);
      sink = [&](int j, float* const* rows, int) {
        for (int c = 0; c < nc; ++c) std::memcpy(next.data() + c * plane + std::size_t(j) * ow, rows[c], std::size_t(ow) * 4);
      };
    } else if (out->pfm) {
      out->f32 = Image<float>(ow, oh, nc);
      sink = [&](int j, float* const* rows, int) {
        float* d = out->f32.samples().data() + std::size_t(j) * ow * nc;
        for (int i = 0; i < ow; ++i)
          for (int c = 0; c < nc; ++c) d[std::size_t(i) * nc + c] = rows[c][i];
      };
    } else if (out->depth == 16) {
      if (out->u16.width() != ow || out->u16.height() != oh) out->u16 = Image<uint16_t>(ow, oh, nc);
      sink = [&](int j, float* const* rows, int) {
        uint16_t* d = out->u16.samples().data() + std::size_t(j) * ow * nc;
        for (int i = 0; i < ow; ++i)
          for (int c = 0; c < nc; ++c)
            d[std::size_t(i) * nc + c] = uint16_t(std::nearbyint(std::min(std::max(rows[c][i] * scale, 0.0f), 65535.0f)));
      };
    } else {
      if (out->u8.width() != ow || out->u8.height() != oh) out->u8 = Image<uint8_t>(ow, oh, nc);
      sink = [&](int j, float* const* rows, int) {
        if (scale != 1.0f)
          for (int c = 0; c < nc; ++c)
            for (int i = 0; i < ow; ++i) rows[c][i] *= scale;
        engine::pack_row_f32(rows, nc, ow, out->u8.samples().data() + std::size_t(j) * ow * nc);
      };
    }
    const bool new_map = !eng.has_maps();
    const auto tg = std::chrono::steady_clock::now();
    eng.gather(sink);
    if (step == 0)
      log("rt-warp: engine planes %.0f MB%s\n", eng.plane_bytes() / 1e6,
          repeat > 1 ? (", map kept for the repeats " + std::to_string(eng.kept_map_bytes() / 1000000) + " MB").c_str() : "");
    log("rt-warp: step %d/%d: prefilter %.3f s, %s%.3f s (thread time: %smap %.3f s, reconstruction %.3f s)\n", step + 1,
        repeat, t_pre, new_map ? "map + reconstruction " : "reconstruction ", seconds_since(tg), "",
        eng.map_thread_s, eng.gather_thread_s);
    if (!last) {
      cur.swap(next);
      w = ow, h = oh;
    }
  }
  eng.release_planes();
  out->width = ow;
  out->height = oh;
}

int run(int argc, char** argv) {
  std::string kernel_name, calib_arg, remap_arg;
  std::optional<LensModel> model;
  std::optional<std::string> alpha_option;  // "--alpha" or "--balance"
  Plan plan;
  int repeat = 1, depth = 0;
  bool quiet = false, overwrite = false, antialias = true, reference_path = false, list = false, simd = false;
  int threads = int(default_threads());
  platform::WriteOptions write_options;
  platform::ReadLimits read_limits;  // --max-pixels
  // The tools' one default (rt-camera, the GStreamer element): constant with fill 0, as OpenCV's
  // remap / warpAffine (BORDER_CONSTANT); the prefilter still extends the image half-symmetrically.
  BorderSpec border{Border::kConstant, 0.0};
  bool fill_given = false;
  std::vector<std::string> files;
  auto alpha = [&](const char* name) {
    return [&, name](const std::string& v) {
      if (alpha_option) throw UsageError(std::string(name) + ": --alpha / --balance given twice");
      alpha_option = name;
      plan.alpha = cli::parse_number(v, cli::Range::closed(0, 1));
    };
  };
  cli::Parser p("rt-warp", "rt-warp [options] IN OUT\nrt-warp --list-kernels | --simd-targets", kAbout);
  p.text("--kernel", "NAME", "kernel by its JSON name (--list-kernels)",
         [&](const std::string& v) { kernel_name = v; }, default_kernel() ? default_kernel()->name : "")
      .text("--rotate", "DEG", "turn the content DEG counter-clockwise on screen about ((W-1)/2, (H-1)/2)",
            [&](const std::string& v) { plan.ops.push_back({Op::kRotate, {}, cli::parse_number(v), 0, 0, {}}); })
      .text("--translate", "DX,DY", "move the content by (+DX, +DY): out(x) = in(x - d)",
            [&](const std::string& v) {
              const auto t = parse_list(v, 2, "--translate");
              plan.ops.push_back({Op::kProjective, translation(t[0], t[1]), 0, 0, 0, {}});
            })
      .text("--affine", "a,b,c,d,e,f", "forward map [x';y'] = [a b; d e][x;y] + [c;f] (inverted by the tool)",
            [&](const std::string& v) {
              const auto t = parse_list(v, 6, "--affine");
              plan.ops.push_back({Op::kProjective, affine(t[0], t[1], t[2], t[3], t[4], t[5]), 0, 0, 0, {}});
            })
      .text("--homography", "h1,..,h9", "forward 3x3 matrix, row-major, [x' y' w'] = H [x y 1]",
            [&](const std::string& v) {
              const auto t = parse_list(v, 9, "--homography");
              std::array<double, 9> h;
              for (int k = 0; k < 9; ++k) h[k] = t[k];
              plan.ops.push_back({Op::kProjective, homography(h), 0, 0, 0, {}});
            })
      .text("--resize", "WxH",
            "output size WxH (pixel areas aligned); downscaling averages the reconstruction over each output "
            "pixel (antialiasing)",
            [&](const std::string& v) {
              Op op{Op::kResize, {}, 0, 0, 0, {}};
              parse_size(v, &op.width, &op.height);
              plan.ops.push_back(op);
            })
      .flag("--no-antialias", "point-sample when downscaling", [&] { antialias = false; })
      .text("--remap", "MAP",
            "a per-pixel map like OpenCV remap (the input x and y of each output pixel): MAP.npy, numpy float32 "
            "(H, W, 2), x then y; MAP.pfm, 3-channel PFM x, y, 0; or X,Y: two single-channel .npy (H, W) / PFM "
            "files. The output has the map's size; not combinable with other warps",
            [&](const std::string& v) {
              remap_arg = v;  // read after the command line is checked
              plan.ops.push_back({Op::kRemap, {}, 0, 0, 0, {}});
            })
      .text("--undistort,--calib", "CALIB",
            "undistort / rectify with a calibration: OpenCV FileStorage YAML, JSON or XML, ROS camera_info "
            "YAML, ROS camera_calibration INI (ost.txt); stereo: CALIB as FILE:left|right or "
            "INTRINSICS,EXTRINSICS:left|right",
            [&](const std::string& v) {
              if (!calib_arg.empty()) throw UsageError("--undistort / --calib given twice");
              calib_arg = v;
              plan.ops.push_back({Op::kUndistort, {}, 0, 0, 0, {}});
            })
      .text("--model", "pinhole|fisheye", "lens model when the file does not say (decides 4 coefficients)",
            [&](const std::string& m) {
              if (m == "pinhole") model = LensModel::kPinhole;
              else if (m == "fisheye") model = LensModel::kFisheye;
              else throw UsageError("--model: expected pinhole or fisheye, got '" + m + "'");
            })
      .text("--alpha", "A",
            "new camera matrix for 0 <= A <= 1 as cv2.getOptimalNewCameraMatrix (0: only valid pixels, 1: "
            "every source pixel) or, fisheye, as cv2.fisheye.estimateNewCameraMatrixForUndistortRectify's "
            "balance",
            alpha("--alpha"), "the file's P, else K")
      .text("--balance", "B", "the fisheye name of --alpha (refused for a pinhole calibration)", alpha("--balance"))
      .integer("--repeat", "N", "apply the warp N times, unclipped and unquantized in between", &repeat, 1, 100000)
      .text("--border", "MODE",
            "constant | half-symmetric | whole-symmetric | clamp; OpenCV's names: reflect = half-symmetric, "
            "reflect101 = whole-symmetric, replicate = clamp",
            [&](const std::string& v) {
              if (!parse_border(v.c_str(), &border.mode))
                throw UsageError("--border: unknown border '" + v + "' (" + border_names_help() + ")");
            },
            "constant")
      .text("--fill", "V", "value outside the image with --border constant",
            [&](const std::string& v) {
              border.fill = cli::parse_number(v);
              fill_given = true;
            },
            "0")
      .text("--depth", "8|16",
            "sample depth of PNG/PGM/PPM output; an integer input's range is scaled onto it; PFM output is "
            "float in the input's units",
            [&](const std::string& d) {
              if (d != "8" && d != "16") throw UsageError("--depth: expected 8 or 16");
              depth = std::atoi(d.c_str());
            },
            "16 for 16-bit input, else 8")
      .flag("--reference", "the double precision reference path (what the published quality numbers use)",
            &reference_path)
      .integer("--threads", "N", "engine threads (default: all cores); the output is the same for every N", &threads, 1, 256)
      .integer("--max-pixels", "N",
               "largest input image, width * height, checked from its header before anything is allocated (an "
               "8-bit RGB image at the default takes 600 MB decoded)",
               &read_limits.max_pixels, 1, 1LL << 40)
      .text("--png-level", "N",
            "PNG zlib level 0..9 (default: OpenCV's fast setting: level 1, Sub filter, Z_RLE; an explicit N "
            "uses zlib's default strategy and adaptive filters)",
            [&](const std::string& v) { write_options.png_level = int(cli::parse_integer(v, 0, 9)); })
      .integer("--jpeg-quality", "Q", "JPEG quality 1..100", &write_options.jpeg_quality, 1, 100)
      .text("--jpeg-subsampling", "S", "420 | 422 | 444: chroma subsampling of colour JPEG output",
            [&](const std::string& v) {
              if (v == "420") write_options.jpeg_subsampling = platform::JpegSubsampling::k420;
              else if (v == "422") write_options.jpeg_subsampling = platform::JpegSubsampling::k422;
              else if (v == "444") write_options.jpeg_subsampling = platform::JpegSubsampling::k444;
              else throw UsageError("--jpeg-subsampling: expected 420, 422 or 444, got '" + v + "'");
            },
            "420")
      .flag("--overwrite", cli::kOverwriteHelp, &overwrite)
      .flag("--quiet", "no progress on stderr (default: a line per step with its time)", &quiet)
      .flag("--list-kernels", "the kernels of this build", &list)
      .flag("--simd-targets", "the build architecture and the Highway SIMD targets this CPU runs", &simd)
      .positional("IN OUT", "", [&](const std::string& v) { files.push_back(v); }, true)
      .epilog("Exit status: 0 success, 1 bad input or failure (message on stderr), 2 usage error.");
  if (argc < 2) throw UsageError("missing IN and OUT (see --help)");
  if (auto rc = p.parse(argc, argv)) return *rc;
  if (list) return list_kernels();
  if (simd) return print_simd_targets();
  if (files.size() != 2) throw UsageError("expected IN and OUT, got " + std::to_string(files.size()) + " file argument(s)");
  if (fill_given && border.mode != Border::kConstant) throw UsageError("--fill only applies with --border constant");
  if (model && calib_arg.empty()) throw UsageError("--model only applies with --undistort");
  if (alpha_option && calib_arg.empty()) throw UsageError(*alpha_option + " only applies with --undistort");
  for (const Op& op : plan.ops)
    if (op.kind == Op::kRemap && plan.ops.size() > 1)
      throw UsageError("--remap cannot be combined with other warps (apply them in separate runs)");
  const std::string &in_path = files[0], &out_path = files[1];
  const platform::FileFormat out_format = platform::file_format_for(out_path);  // fail before any work
  if (out_format == platform::FileFormat::kJpeg && depth == 16) throw UsageError("--depth 16: JPEG holds 8-bit samples");
  {
    // Never over an input (also through a link); an existing OUT only with --overwrite.
    std::vector<std::string> inputs{in_path, remap_arg};
    if (!calib_arg.empty()) {
      std::string calib_path;
      StereoSide side;
      split_calibration_argument(calib_arg, &calib_path, &side);
      inputs.push_back(calib_path);
    }
    try {
      cli::check_outputs({out_path}, inputs, overwrite);
    } catch (const cli::UsageError& e) {
      throw UsageError(e.what());
    }
  }
  platform::check_writable(out_path);   // an unwritable folder fails now, not after the warp
  cli::install_interrupt_cleanup();     // SIGINT / SIGTERM / SIGHUP mid-write leave no temporary file

  const KernelDef* kernel = kernel_name.empty() ? default_kernel() : find_kernel(kernel_name);
  if (!kernel) {
    throw UsageError(kernel_name.empty() ? "this build has no kernels" : "unknown kernel '" + kernel_name +
                                                                              "'; known: " + kernel_names());
  }
  if (!remap_arg.empty()) {  // after the command line is checked: files are read only then
    plan.remap = read_map_file(remap_arg);  // .npy (H, W, 2), PFM x y 0, or X,Y
    validate_map(plan.remap);  // non-finite coordinates are refused here
  }
  auto log = [&](const char* fmt, auto... v) {
    if (quiet) return;
    // Without arguments the text is printed as is (clang's -Wformat-security refuses a
    // non-literal format string without arguments); every such call passes a plain literal.
    if constexpr (sizeof...(v) == 0)
      std::fputs(fmt, stderr);
    else
      std::fprintf(stderr, fmt, v...);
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

  // Engine path: the grids, line plans and map sample for the input's size (from its header) are
  // prepared on a second thread while the image decodes.
  auto t0 = std::chrono::steady_clock::now();
  rt_warp::EngineWarp eng(*kernel, border, threads);
  int prep_w = -1, prep_h = -1, prep_ow = 0, prep_oh = 0;
  bool prep_ok = false;
  std::atomic<bool> decoded{false};
  struct Joiner {
    std::thread t;
    std::atomic<bool>* done;
    ~Joiner() {
      done->store(true);
      if (t.joinable()) t.join();
    }
  } preparer{std::thread(), &decoded};
  if (!reference_path && platform::read_image_size(in_path, &prep_w, &prep_h, read_limits)) {
    preparer.t = std::thread([&] {
      try {
        double bx, by;
        PointMap f = plan.build(prep_w, prep_h, &prep_ow, &prep_oh, &bx, &by, antialias);
        if (bx > 0 || by > 0) return;
        eng.prepare(prep_w, prep_h, prep_ow, prep_oh, std::move(f), repeat > 1);
        prep_ok = true;
        eng.prebuild_maps(decoded);  // the first bands' maps while the image still decodes
      } catch (const std::exception&) {
        // The same error comes again on the main thread's path, with its context.
      }
    });
  }
  platform::ImageFile in = platform::read_image(in_path, read_limits);
  decoded.store(true);
  if (preparer.t.joinable()) preparer.t.join();
  platform::require_finite_samples(in, in_path);  // the check rt-camera's still source makes too
  log("rt-warp: read %s: %dx%d, %d channel(s) (%.3f s)\n", in_path.c_str(), in.width(), in.height(), in.channels(),
      seconds_since(t0));
  if (plan.ops.empty()) log("rt-warp: no warp given: identity (the reconstruction at the samples)\n");
  bool antialias_note = false;
  for (const Op& op : plan.ops)
    if (op.kind == Op::kResize && plan.ops.size() > 1) antialias_note = true;
  if (antialias_note && antialias)
    std::fprintf(stderr, "rt-warp: note: --resize combined with other warps is point-sampled (no antialiasing)\n");

  // The path: the engine unless --reference, a box-integrated (antialiased) downscale, or a warp
  // the engine cannot take.
  Output out;
  out.depth = depth ? depth : (in.format == platform::SampleFormat::kU16 && out_format != platform::FileFormat::kJpeg) ? 16 : 8;
  out.pfm = out_format == platform::FileFormat::kPfm;
  int ow, oh;
  {
    double bx, by;
    plan.build(in.width(), in.height(), &ow, &oh, &bx, &by, antialias);
    if (!reference_path && (bx > 0 || by > 0)) {
      log("rt-warp: note: antialiased downscaling (box-integrated weights) is not a point map: it runs on the "
          "reference path (--no-antialias point-samples on the engine)\n");
      reference_path = true;
    }
    if (!reference_path) {
      const std::string why = rt_warp::engine_refusal(*kernel, in.width(), in.height(), ow, oh, in.channels());
      if (!why.empty()) {
        std::fprintf(stderr, "rt-warp: note: the engine takes %s: running on the reference path\n", why.c_str());
        reference_path = true;
      }
    }
  }
  log("rt-warp: kernel %s, border %s, %s\n", kernel->name, border_name(border.mode),
      reference_path ? "reference path (double precision)"
                     : ("engine (float32, " + active_simd_target() + ", " + std::to_string(threads) +
                        (threads == 1 ? " thread)" : " threads)")).c_str());
  if (reference_path) {
    run_reference(std::move(in), plan, *kernel, border, repeat, antialias, log, &out);
  } else {
    const bool prepared = prep_ok && prep_w == in.width() && prep_h == in.height();
    run_engine(std::move(in), plan, eng, prepared ? prep_w : -1, prepared ? prep_h : -1, ow, oh, repeat, log, &out);
  }

  t0 = std::chrono::steady_clock::now();
  if (out.pfm) {
    platform::write_image(out_path, out.f32.view(), write_options);
  } else if (out.depth == 16) {
    platform::write_image(out_path, out.u16.view(), write_options);
  } else {
    platform::write_image(out_path, out.u8.view(), write_options);
  }
  log("rt-warp: wrote %s: %dx%d (%.3f s)\n", out_path.c_str(), out.width, out.height, seconds_since(t0));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "rt-warp: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "rt-warp: error: out of memory (a smaller --max-pixels refuses such inputs up front)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rt-warp: error: %s\n", e.what());
    return 1;
  }
}
