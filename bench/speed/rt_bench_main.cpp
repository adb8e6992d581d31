// rt-bench: speed of rt_resample's real-time engine against OpenCV remap, 1920x1080, one thread
// by default, on two maps (the undistortion of K = [1400 0 960; 0 1400 540; 0 0 1],
// D = [-0.28, 0.09, 0.001, -0.0005, -0.01], and a 7 degree rotation about the centre).
//
// For every (map, format, kernel, arithmetic, SIMD target): the median of >= 20 frames of
// Resampler::process (prefilter included), its stage split, Mpixel/s and the static map's memory;
// OpenCV's remap INTER_LINEAR / INTER_CUBIC / INTER_LANCZOS4 with fixed-point maps (convertMaps to
// CV_16SC2 + CV_16UC1) is timed in the same process on the same input, and the ratios printed.
// --json prints one JSON object per case (one per line).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <utility>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "rt_resample/cli.h"
#include "rt_resample/engine/resampler.h"
#include "rt_resample/kernels.h"
#include "rt_resample/simd_targets.h"
#include "rt_resample/warps.h"

#include "bench_frames.h"  // make_map, make_frame, median, thread_cpu_ms, time_median

#include "rt_resample/engine/static_map.h"
#include "rt_resample/reference.h"

#if QIWARP_HAVE_PLATFORM
#include "platform/image_file.h"
#endif

#if QIWARP_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

namespace {

using namespace rt_resample;
using engine::Arithmetic;
using engine::PixelFormat;
using Clock = std::chrono::steady_clock;
using qiwarp_bench::make_frame;
using qiwarp_bench::make_map;
using qiwarp_bench::median;
using qiwarp_bench::thread_cpu_ms;
using qiwarp_bench::time_median;
using qiwarp_bench::Timing;

const char kAbout[] =
    "Speed of rt_resample's real-time engine (prefilter + gather, Resampler::process) against\n"
    "OpenCV remap with fixed-point maps, measured in the same process on the same input.";

[[noreturn]] void usage_error(const std::string& msg) {
  std::fprintf(stderr, "rt-bench: %s (see --help)\n", msg.c_str());
  std::exit(2);
}

// The same for two functions run alternately (a, b, a, b, ...), so that both see the same
// machine state: the pair the speed targets compare.
template <typename A, typename B>
std::pair<Timing, Timing> time_alternating(int frames, A&& a, B&& b) {
  a();
  b();
  std::vector<double> wa, ca, wb, cb;
  for (int i = 0; i < frames; ++i) {
    double c0 = thread_cpu_ms();
    auto t0 = Clock::now();
    a();
    wa.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    ca.push_back(thread_cpu_ms() - c0);
    c0 = thread_cpu_ms();
    t0 = Clock::now();
    b();
    wb.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    cb.push_back(thread_cpu_ms() - c0);
  }
  return {{median(wa), median(ca)}, {median(wb), median(cb)}};
}

struct OpenCvPeers {
  bool have = false;
  Timing linear, cubic, lanczos4;
  std::function<void(int)> run;  // one remap with the given interpolation
};

#if QIWARP_HAVE_OPENCV
// The OpenCV peer of a case: remap of the frame (gray, RGB, RGBA, gray16), or for the formats with
// a chroma grid the same work on planes, untimed splitting aside: the luma plane with the map and
// the chroma plane(s) with the chroma grid's map (engine::chroma_grid_map), U and V interleaved
// (YUYV, NV12: one CV_8UC2 remap) or planar (I420: two CV_8UC1 remaps).
OpenCvPeers time_opencv(PixelFormat f, const std::vector<uint8_t>& frame, int w, int h,
                        const CoordMap& map, int frames) {
  OpenCvPeers p;
  p.run = nullptr;
  struct Job {
    explicit Job(cv::Mat s) : src(std::move(s)) {}
    cv::Mat src, m1, m2, dst;
  };
  auto maps_of = [](const CoordMap& m, Job& j) {
    cv::Mat mx(m.height, m.width, CV_32FC1), my(m.height, m.width, CV_32FC1);
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x) {
        mx.at<float>(y, x) = float(m.x[std::size_t(y) * m.width + x]);
        my.at<float>(y, x) = float(m.y[std::size_t(y) * m.width + x]);
      }
    cv::convertMaps(mx, my, j.m1, j.m2, CV_16SC2);
  };
  auto jobs = std::make_shared<std::vector<Job>>();
  const uint8_t* data = frame.data();
  const auto plane = [&](int rows, int cols, int type, const uint8_t* base, std::size_t stride) {
    cv::Mat m(rows, cols, type);
    for (int y = 0; y < rows; ++y) std::memcpy(m.ptr(y), base + std::size_t(y) * stride, m.cols * m.elemSize());
    return m;
  };
  const CoordMap chroma = engine::chroma_grid_map(f, map);
  switch (f) {
    case PixelFormat::kGray8: jobs->emplace_back(plane(h, w, CV_8UC1, data, w)); break;
    case PixelFormat::kRgb24:
    case PixelFormat::kBgr24: jobs->emplace_back(plane(h, w, CV_8UC3, data, 3 * std::size_t(w))); break;
    case PixelFormat::kRgba32: jobs->emplace_back(plane(h, w, CV_8UC4, data, 4 * std::size_t(w))); break;
    case PixelFormat::kGray16: jobs->emplace_back(plane(h, w, CV_16UC1, data, 2 * std::size_t(w))); break;
    case PixelFormat::kYuyv: {
      cv::Mat y(h, w, CV_8UC1), uv(h, w / 2, CV_8UC2);
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
          const uint8_t* px = data + std::size_t(j) * 2 * w + 2 * i;
          y.at<uint8_t>(j, i) = px[0];
          uv.ptr<uint8_t>(j)[i] = px[1];  // U at even i, V at odd i: interleaved U,V at half width
        }
      jobs->emplace_back(y);
      jobs->emplace_back(uv);
      break;
    }
    case PixelFormat::kNv12:
      jobs->emplace_back(plane(h, w, CV_8UC1, data, w));
      jobs->emplace_back(plane(h / 2, w / 2, CV_8UC2, data + std::size_t(w) * h, w));
      break;
    case PixelFormat::kI420:
      jobs->emplace_back(plane(h, w, CV_8UC1, data, w));
      jobs->emplace_back(plane(h / 2, w / 2, CV_8UC1, data + std::size_t(w) * h, w / 2));
      jobs->emplace_back(plane(h / 2, w / 2, CV_8UC1, data + std::size_t(w) * h * 5 / 4, w / 2));
      break;
    default: return p;  // gray float: no peer
  }
  for (std::size_t i = 0; i < jobs->size(); ++i) maps_of(i == 0 ? map : chroma, (*jobs)[i]);
  cv::setNumThreads(1);
  p.run = [jobs](int interp) {
    for (Job& j : *jobs) cv::remap(j.src, j.dst, j.m1, j.m2, interp, cv::BORDER_REFLECT);
  };
  p.have = true;
  p.linear = time_median(frames, [&] { p.run(cv::INTER_LINEAR); });
  p.cubic = time_median(frames, [&] { p.run(cv::INTER_CUBIC); });
  p.lanczos4 = time_median(frames, [&] { p.run(cv::INTER_LANCZOS4); });
  return p;
}
#endif

// Single-thread streaming bandwidth (bytes read + written per second) of memcpy over buffers far
// larger than the caches: the denominator of the memory floor.
double copy_bandwidth_bytes_per_s() {
  const std::size_t n = std::size_t(64) << 20;
  std::vector<uint8_t> a(n, 1), b(n, 2);
  const Timing t = time_median(5, [&] { std::memcpy(b.data(), a.data(), n); });
  return 2.0 * double(n) / (t.cpu_ms * 1e-3);
}

// The kernels the targets name, falling back to the published ones when qi-design has not written
// the optimized ones yet.
std::vector<std::string> default_kernels() {
  std::vector<std::string> out;
  for (const char* base : {"sacht-linear", "sacht-quadratic", "sacht-cubic"}) {
    const std::string published = std::string("sacht-published-") + (base + 6);
    if (find_kernel(base)) out.push_back(base);
    else if (find_kernel(published)) out.push_back(published);
  }
  return out;
}

// The speed targets of issue #14 (the second round; the first round's were 1.0 / 1.2 / 0.4 for
// every format): the time allowed as a multiple of the OpenCV peer's. Interleaved RGB formats
// take the RGB24 row, every other format (gray, YUYV, NV12, I420) the GRAY8 one.
bool target_for(const std::string& kernel, PixelFormat f, const char** peer, double* ratio) {
  const bool rgb = f == PixelFormat::kRgb24 || f == PixelFormat::kBgr24 || f == PixelFormat::kRgba32;
  if (kernel.find("linear") != std::string::npos) { *peer = "linear"; *ratio = rgb ? 0.55 : 0.45; return true; }
  if (kernel.find("quadratic") != std::string::npos) { *peer = "linear"; *ratio = rgb ? 0.65 : 0.50; return true; }
  if (kernel.find("cubic") != std::string::npos) { *peer = "cubic"; *ratio = 0.20; return true; }
  return false;
}

// With more than one engine thread: the allowed wall time against one thread's (issue #14).
constexpr double kThreadsTarget = 0.6;

#if QIWARP_HAVE_PLATFORM
// Double reference at a map: prefilter, then reconstruction (interleaved channels).
std::vector<double> reference_at(const std::vector<double>& img, int w, int h, int ch, const KernelDef& k,
                                 const CoordMap& map) {
  std::vector<double> c = img;
  reference::prefilter(interleaved_view(c.data(), w, h, ch), k, {});
  std::vector<double> out(std::size_t(map.width) * map.height * ch);
  reference::resample(interleaved_view<const double>(c.data(), w, h, ch), map, k, {},
                      interleaved_view(out.data(), map.width, map.height, ch));
  return out;
}

int run_quality(const std::vector<std::string>& images, const std::vector<std::string>& kernels,
                const std::vector<std::string>& maps, bool json) {
  for (const std::string& path : images) {
    const platform::ImageFile f = platform::read_image(path);
    if (f.format != platform::SampleFormat::kU8 || (f.channels() != 1 && f.channels() != 3))
      throw std::runtime_error(path + ": --quality takes 8-bit gray or RGB images");
    const int w = f.width(), h = f.height(), ch = f.channels();
    const std::vector<uint8_t>& bytes = f.u8.samples();
    const std::vector<double> img(bytes.begin(), bytes.end());
    const PixelFormat fmt = ch == 1 ? PixelFormat::kGray8 : PixelFormat::kRgb24;
    for (const std::string& map_name : maps) {
      const CoordMap map = make_map(map_name, w, h);
      for (const std::string& kname : kernels) {
        const KernelDef& k = *find_kernel(kname);
        const engine::PlaneLayout L = engine::plane_layout_for(w, h, k.support);
        const CoordMap qmap = engine::StaticMap(map, k.support, L, {}).quantized_positions();
        const auto exact = reference_at(img, w, h, ch, k, map);
        const auto quant = reference_at(img, w, h, ch, k, qmap);
        double se = 0;
        for (std::size_t i = 0; i < exact.size(); ++i) se += (exact[i] - quant[i]) * (exact[i] - quant[i]);
        const double psnr = 10 * std::log10(255.0 * 255.0 * double(exact.size()) / se);
        double worst[2] = {0, 0};
        for (int a = 0; a < 2; ++a) {
          engine::ResamplerOptions o;
          o.arithmetic = a == 0 ? Arithmetic::kFixed : Arithmetic::kFloat;
          engine::Resampler r(k, fmt, w, h, map, o);
          std::vector<uint8_t> out(bytes.size());
          r.process(interleaved_view<const uint8_t>(bytes.data(), w, h, ch), interleaved_view(out.data(), w, h, ch));
          for (std::size_t i = 0; i < out.size(); ++i)
            worst[a] = std::max(worst[a], std::fabs(out[i] - std::min(255.0, std::max(0.0, quant[i]))));
        }
        if (json)
          std::printf("{\"image\":\"%s\",\"map\":\"%s\",\"kernel\":\"%s\",\"phases\":256,"
                      "\"phase_psnr_db\":%.3f,\"fixed_max_abs_diff\":%.3f,\"float_max_abs_diff\":%.3f}\n",
                      path.c_str(), map_name.c_str(), kname.c_str(), psnr, worst[0], worst[1]);
        else
          std::printf("%-50s %-9s %-18s phase PSNR %6.2f dB  fixed max |d| %.3f  float(u8) max |d| %.3f\n",
                      path.c_str(), map_name.c_str(), kname.c_str(), psnr, worst[0], worst[1]);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  bool json = false, opencv = true;
  int frames = 25, threads = 1, w = 1920, h = 1080;
  std::vector<std::string> kernels, formats = {"gray8", "rgb24"}, maps = {"undistort", "rotate7"};
  std::vector<std::string> targets = available_simd_targets(), arith = {"fixed", "float"};
  bool quality = false;
  std::vector<std::string> quality_images = {"/usr/lib/python3/dist-packages/skimage/data/astronaut.png",
                                             "/usr/lib/python3/dist-packages/skimage/data/camera.png"};
  targets.erase(std::remove_if(targets.begin(), targets.end(),
                               [](const std::string& t) { return t == "SCALAR" || t == "EMU128" || t == "SSSE3"; }),
                targets.end());
  namespace cli = rt_resample::cli;
  cli::Parser p("rt-bench", "rt-bench [options]", kAbout);
  p.flag("--json", "one JSON object per case on stdout (else a table)", &json)
      .integer("--frames", "N", "frames per measurement, the median is reported", &frames, 1, 100000)
      .text("--kernels,--kernel", "a,b", "kernels (default: sacht-linear, sacht-quadratic, sacht-cubic, or their "
            "published versions when the optimized ones are absent)",
            [&](const std::string& v) { kernels = cli::split_list(v); })
      .text("--formats,--format", "a,b", "gray8 (or grey), rgb24, bgr24, rgba32, yuyv, nv12, i420, gray16",
            [&](const std::string& v) { formats = cli::split_list(v); }, "gray8,rgb24")
      .text("--maps", "a,b", "undistort, rotate7", [&](const std::string& v) { maps = cli::split_list(v); },
            "undistort,rotate7")
      .text("--targets", "a,b", "Highway targets, e.g. AVX3,AVX2,SSE4 (default: every available one)",
            [&](const std::string& v) { targets = cli::split_list(v); })
      .text("--arithmetic", "a,b", "fixed, float (gray16 is always float)",
            [&](const std::string& v) { arith = cli::split_list(v); }, "fixed,float")
      .integer("--threads", "N", "engine threads (OpenCV is always run with 1)", &threads, 1, 256)
      .text("--size", "WxH", "frame size (the maps scale with it), 16 <= W, H <= 16000",
            [&](const std::string& s) {
              char tail = 0;
              if (std::sscanf(s.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 16000 ||
                  h > 16000)
                throw std::invalid_argument("wants WxH with 16 <= W, H <= 16000, got '" + s + "'");
            },
            "1920x1080")
      .flag("--no-opencv", "skip the OpenCV peers", [&] { opencv = false; })
      .add({{"--quality"}, cli::Option::Arg::kOptional, "A.png,..",
            "instead of timing: on each image (default: python3-skimage's astronaut and camera) and map, "
            "the PSNR of 1/256-pixel phases against exact phases (double reference), and the largest "
            "difference of the fixed and float engine from the double reference at the quantized phases",
            "",
            [&](const std::optional<std::string>& v) {
              quality = true;
              if (v) quality_images = cli::split_list(*v);
            }})
      .epilog("Numbers measured under qemu (aarch64 cross builds) are emulation, not timings.");
  if (auto rc = p.parse(argc, argv)) return *rc;
  if (kernels.empty()) kernels = default_kernels();
  if (kernels.empty()) usage_error("no kernel available: the generated kernel header is empty");
  for (const std::string& k : kernels)
    if (!find_kernel(k)) usage_error("--kernels: unknown kernel '" + k + "' (have: " + kernel_names() + ")");
  std::vector<PixelFormat> fmts;
  for (const std::string& f : formats) {
    PixelFormat pf;
    if (!engine::parse_pixel_format(f, &pf))
      usage_error("--formats: unknown format '" + f + "' (gray8 or grey, rgb24, bgr24, rgba32, yuyv, nv12, i420, gray16)");
    fmts.push_back(pf);
  }
  for (const std::string& m : maps)
    if (m != "undistort" && m != "rotate7") usage_error("--maps: unknown map '" + m + "' (undistort, rotate7)");
  if (quality) {
#if QIWARP_HAVE_PLATFORM
    try {
      return run_quality(quality_images, kernels, maps, json);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rt-bench: %s\n", e.what());
      return 1;
    }
#else
    usage_error("--quality needs PNG input (rt_platform), absent from this build");
#endif
  }
  for (const std::string& a : arith)
    if (a != "fixed" && a != "float") usage_error("--arithmetic: unknown arithmetic '" + a + "' (fixed, float)");
  for (const std::string& t : targets) {
    if (!force_simd_target(t)) usage_error("--targets: SIMD target '" + t + "' is not available on this machine");
  }
  force_simd_target("");
  if (targets.empty()) targets.push_back(active_simd_target());
#if !QIWARP_HAVE_OPENCV
  opencv = false;
#endif
  if (!json)
    std::printf("rt-bench %dx%d, %d frames (median), engine threads %d, OpenCV %s; times are %s\n", w, h, frames,
                threads, opencv ? "remap 1 thread, CV_16SC2 maps" : "not measured",
                threads == 1 ? "thread CPU time (wall in brackets)" : "wall time");

  const double bandwidth = copy_bandwidth_bytes_per_s();
  if (!json) std::printf("single-thread copy bandwidth %.1f GB/s (read + write)\n", bandwidth * 1e-9);
  int failures = 0;
  for (const std::string& map_name : maps) {
    const CoordMap map = make_map(map_name, w, h);
    for (PixelFormat f : fmts) {
      const std::vector<uint8_t> frame = make_frame(f, w, h);
      std::vector<uint8_t> out(engine::packed_frame_bytes(f, map.width, map.height));
      OpenCvPeers cv;
#if QIWARP_HAVE_OPENCV
      if (opencv) cv = time_opencv(f, frame, w, h, map, frames);
#endif
      if (!json && cv.have)
        std::printf("\n%s %s: OpenCV remap cpu (wall) ms: linear %.2f (%.2f), cubic %.2f (%.2f), lanczos4 %.2f (%.2f)\n",
                    map_name.c_str(), engine::pixel_format_name(f), cv.linear.cpu_ms, cv.linear.wall_ms,
                    cv.cubic.cpu_ms, cv.cubic.wall_ms, cv.lanczos4.cpu_ms, cv.lanczos4.wall_ms);
      for (const std::string& kname : kernels) {
        const KernelDef& k = *find_kernel(kname);
        for (const std::string& a : arith) {
          const Arithmetic ar = a == "fixed" ? Arithmetic::kFixed : Arithmetic::kFloat;
          if (ar == Arithmetic::kFixed && f == PixelFormat::kGray16) continue;
          for (const std::string& t : targets) {
            force_simd_target(t);
            engine::ResamplerOptions o;
            o.arithmetic = ar;
            o.threads = threads;
            try {
              engine::Resampler r(k, f, w, h, map, o);
              const auto in = engine::packed_frame(f, w, h, static_cast<const uint8_t*>(frame.data()));
              const auto dst = engine::packed_frame(f, map.width, map.height, out.data());
              std::vector<double> pre, gat;
              auto ours = [&] {
                r.process(in, dst);
                pre.push_back(threads == 1 ? r.last_times().prefilter_cpu_ms : r.last_times().prefilter_ms);
                gat.push_back(threads == 1 ? r.last_times().gather_cpu_ms : r.last_times().gather_ms);
              };
              const char* peer = nullptr;
              double allowed = 0;
              const bool has_target = target_for(kname, f, &peer, &allowed);
              Timing me, peer_t;
              if (cv.have && has_target) {
#if QIWARP_HAVE_OPENCV
                const int interp = std::string(peer) == "cubic" ? cv::INTER_CUBIC : cv::INTER_LINEAR;
                std::tie(me, peer_t) = time_alternating(frames, ours, [&] { cv.run(interp); });
#endif
              } else {
                me = time_median(frames, ours);
              }
              // More threads: the same case on one thread, timed alternately with this one (wall
              // time both), and its output compared byte for byte.
              Timing one_t, many_t;
              bool identical = true;
              if (threads > 1) {
                engine::ResamplerOptions o1 = o;
                o1.threads = 1;
                engine::Resampler r1(k, f, w, h, map, o1);
                std::vector<uint8_t> out1(out.size());
                const auto dst1 = engine::packed_frame(f, map.width, map.height, out1.data());
                std::tie(one_t, many_t) =
                    time_alternating(frames, [&] { r1.process(in, dst1); }, [&] { r.process(in, dst); });
                identical = out1 == out;
              }
              const bool threads_met = threads > 1 && many_t.wall_ms <= kThreadsTarget * one_t.wall_ms;
              // Single-thread comparisons use thread CPU time (robust on a shared machine).
              const bool use_cpu = threads == 1;
              const double ms = use_cpu ? me.cpu_ms : me.wall_ms;
              const double mpix = double(map.width) * map.height / (ms * 1e3);
              const double peer_ms = use_cpu ? peer_t.cpu_ms : peer_t.wall_ms;
              const double ratio = cv.have && has_target ? ms / peer_ms : 0;
              // Floor: the frame read and written once, the map read once, and every coefficient
              // plane written by the prefilter and read back by the gather.
              const double coeff_bytes = double(r.plane_bytes());
              const double floor_bytes = double(frame.size() + out.size() + r.map_bytes()) + 2.0 * coeff_bytes;
              const double floor_ms = floor_bytes / bandwidth * 1e3;
              const double lin = use_cpu ? cv.linear.cpu_ms : cv.linear.wall_ms;
              const double cub = use_cpu ? cv.cubic.cpu_ms : cv.cubic.wall_ms;
              const double lan = use_cpu ? cv.lanczos4.cpu_ms : cv.lanczos4.wall_ms;
              if (json) {
                std::printf("{\"kernel\":\"%s\",\"format\":\"%s\",\"map\":\"%s\",\"target\":\"%s\","
                            "\"arithmetic\":\"%s\",\"threads\":%d,\"width\":%d,\"height\":%d,\"frames\":%d,"
                            "\"time\":\"%s\",\"ms_median\":%.4f,\"wall_ms_median\":%.4f,\"cpu_ms_median\":%.4f,"
                            "\"mpix_per_s\":%.2f,\"prefilter_ms_median\":%.4f,"
                            "\"gather_ms_median\":%.4f,\"map_bytes\":%zu,\"map_bytes_per_pixel\":%.3f,"
                            "\"buffer_bytes\":%zu,\"memory_floor_ms\":%.4f",
                            kname.c_str(), engine::pixel_format_name(f), map_name.c_str(), t.c_str(), a.c_str(),
                            threads, w, h, frames, use_cpu ? "thread_cpu" : "wall", ms, me.wall_ms, me.cpu_ms, mpix,
                            median(pre), median(gat), r.map_bytes(), r.map_bytes_per_pixel(), r.buffer_bytes(), floor_ms);
                if (cv.have) {
                  std::printf(",\"opencv_linear_ms_median\":%.4f,\"opencv_cubic_ms_median\":%.4f,"
                              "\"opencv_lanczos4_ms_median\":%.4f,\"ratio_vs_opencv_linear\":%.4f,"
                              "\"ratio_vs_opencv_cubic\":%.4f,\"ratio_vs_opencv_lanczos4\":%.4f",
                              lin, cub, lan, ms / lin, ms / cub, ms / lan);
                  if (has_target)
                    std::printf(",\"target_peer\":\"opencv_%s\",\"target_peer_ms_median_alternated\":%.4f,"
                                "\"target_ratio\":%.2f,\"ratio\":%.4f,\"meets_target\":%s",
                                peer, peer_ms, allowed, ratio, ratio <= allowed ? "true" : "false");
                }
                if (threads > 1)
                  std::printf(",\"one_thread_wall_ms_median_alternated\":%.4f,\"threads_wall_ms_median_alternated\":%.4f,"
                              "\"speedup_vs_1_thread\":%.3f,\"threads_target_ratio\":%.2f,\"meets_threads_target\":%s,"
                              "\"bit_identical_to_1_thread\":%s",
                              one_t.wall_ms, many_t.wall_ms, one_t.wall_ms / many_t.wall_ms, kThreadsTarget,
                              threads_met ? "true" : "false", identical ? "true" : "false");
                std::printf("}\n");
              } else {
                std::printf("  %-24s %-5s %-5s %7.2f ms (prefilter %5.2f, gather %5.2f; wall %6.2f) %6.1f Mpix/s map %.2f B/px",
                            kname.c_str(), a.c_str(), t.c_str(), ms, median(pre), median(gat), me.wall_ms, mpix,
                            r.map_bytes_per_pixel());
                if (cv.have && has_target)
                  std::printf("  vs OpenCV %s %.2f ms: x%.2f [target <= %.2f: %s]", peer, peer_ms, ratio, allowed,
                              ratio <= allowed ? "met" : "MISSED");
                if (threads > 1)
                  std::printf("  vs 1 thread %.2f ms: x%.2f (speedup %.2f) [target <= %.1f: %s]%s", one_t.wall_ms,
                              many_t.wall_ms / one_t.wall_ms, one_t.wall_ms / many_t.wall_ms, kThreadsTarget,
                              threads_met ? "met" : "MISSED", identical ? "" : " OUTPUT DIFFERS FROM 1 THREAD");
                std::printf("\n");
              }
              std::fflush(stdout);
              if (!identical) ++failures;
            } catch (const std::exception& e) {
              std::fprintf(stderr, "rt-bench: %s %s %s %s: %s\n", kname.c_str(), engine::pixel_format_name(f),
                           a.c_str(), t.c_str(), e.what());
              ++failures;
            }
          }
        }
      }
      force_simd_target("");
    }
  }
  return failures ? 1 : 0;
}
