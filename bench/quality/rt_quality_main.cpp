// rt-quality: the thesis's resampling-quality experiments (§3.5) for every kernel of the generated
// header, on natural images (default: Debian python3-skimage's astronaut, camera and chelsea).
// Writes a Markdown table, a CSV and an SVG plot of the Figure 3.12 protocol; --compounding writes
// the compounding curves (PSNR after n rotations by 360/n degrees against n); --update-kernels-md
// also writes the kernel table (quality and engine speed) into docs/kernels/kernels.md between its
// markers. The double reference path is used throughout, unclipped and unquantized between steps.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bench_frames.h"
#include "line_plot.h"
#include "platform/image_file.h"
#include "quality_experiments.h"
#include "rt_resample/atomic_output.h"
#include "rt_resample/cli.h"
#include "rt_resample/engine/resampler.h"
#include "rt_resample/image_convert.h"
#include "rt_resample/kernels.h"
#include "rt_resample/quality.h"
#include "rt_resample/simd_targets.h"

namespace {

using namespace rt_resample;

const char kAbout[] =
    "Experiments per kernel and image (PSNR over the central disc of radius 0.4 min(W,H), MSE pooled\n"
    "over channels, peak 255, unclipped float result; SSIM over the same disc):\n"
    "  rot30x12   30 compounded 12-degree rotations about the centre\n"
    "  trans40    40 compounded random translations (components in [-1,1], summing to zero)\n"
    "  fig3.12    90 random translations in groups of 3 returning to the start (final value; the\n"
    "             curve after every group is in the plot and CSV)\n"
    "  half4      4 compounded translations by exactly (0.5, 0.5) (Fig. 3.13 stress case)\n"
    "Writes DIR/quality.md, DIR/quality.csv, DIR/fig3_12_<image>.svg.\n"
    "--compounding: for each kernel and n in --steps, n compounded rotations by 360/n degrees about\n"
    "the centre (a full turn) against the input (n = 30 is rot30x12); writes DIR/compounding.csv and\n"
    "DIR/compounding_<image>.svg.\n"
    "--update-kernels-md FILE: also replaces the lines between '<!-- rt-quality:begin -->' and\n"
    "'<!-- rt-quality:end -->' in FILE with a table of every kernel: its parameters, the mean PSNRs\n"
    "and the engine's ms per 1920x1080 RGB24 frame (1 thread, this machine).\n"
    "Every warp extends the image half-symmetrically (the thesis's border; --border is rt-warp's).";

const char* const kSkimage = quality::kSkimageData;
const char kBeginMarker[] = "<!-- rt-quality:begin -->";
const char kEndMarker[] = "<!-- rt-quality:end -->";
const char kDefaultSteps[] = "1,2,3,4,5,6,7,8,9,10,12,15,20,25,30,40,50,70,100";
// The kernels --compounding plots by default (those present, in the header's order): every sacht-*
// kernel and these baselines.
const char* const kCompoundingBaselines[] = {"bspline1", "bspline3", "omoms3", "omoms5", "keys"};

std::string base_name(const std::string& p) {
  std::string b = p.substr(p.rfind('/') == std::string::npos ? 0 : p.rfind('/') + 1);
  return b.substr(0, b.rfind('.'));
}

struct Row {
  const KernelDef* k = nullptr;
  std::string image;
  quality::Score rot, trans, fig, half;
  std::vector<quality::Score> curve;
};

// f(0), ..., f(count - 1) on `threads` threads (the caller's included); each result goes to its own
// slot, so the output does not depend on the thread count. The first exception is rethrown.
template <typename F>
void parallel_for(int count, int threads, F&& f) {
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex m;
  auto worker = [&] {
    for (int i; (i = next++) < count;) {
      try {
        f(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        next = count;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, count); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool stable(const KernelDef& k) { return k.shift_gain <= 1.001; }

std::string gain_label(const KernelDef& k) {
  char b[128];
  std::snprintf(b, sizeof b, "%s (gain %.3f)", k.name, k.shift_gain);
  return b;
}

const char kStableNote[] = "solid: shift gain <= 1.001 (stable)";
const char kUnstableNote[] = "dashed: gain > 1.001 (amplifies)";

// The Fig. 3.12 curves of `image` as SVG ("" when no row has a curve: --fast).
std::string svg_text(const std::vector<Row>& rows, const std::string& image) {
  quality::LinePlot plot;
  plot.title = "Fig. 3.12 protocol on " + image + ": PSNR (dB, central disc) after every 3 translations";
  plot.x_label = "translations";
  plot.notes = {kStableNote, kUnstableNote};
  int n = 0;
  for (const Row& r : rows) {
    if (r.image != image || r.curve.empty()) continue;
    quality::Series s{gain_label(*r.k), {}, !stable(*r.k)};
    for (std::size_t i = 0; i < r.curve.size(); ++i) s.points.emplace_back(3.0 * double(i + 1), r.curve[i].psnr);
    plot.series.push_back(std::move(s));
    n = std::max<int>(n, int(r.curve.size()));
  }
  plot.x_max = 3.0 * n;
  for (int i = 0; i <= n; i += 5) plot.x_ticks.push_back(3.0 * i);
  return svg_line_plot(plot);
}

// ---- --update-kernels-md -----------------------------------------------------------------

struct Splice {
  std::string before, after;  // FILE up to and including the begin line; from the end line on
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("--update-kernels-md: cannot read " + path);
  std::ostringstream o;
  o << in.rdbuf();
  return o.str();
}

// FILE split around its markers, each alone on its line (trailing blanks and a CR allowed) exactly
// once, begin before end; otherwise a message naming the file.
Splice split_at_markers(const std::string& path) {
  const std::string text = read_text(path);
  std::vector<std::size_t> begins, ends;  // line starts
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    std::string line = text.substr(pos, eol - pos);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '\r')) line.pop_back();
    if (line == kBeginMarker) begins.push_back(pos);
    if (line == kEndMarker) ends.push_back(pos);
    pos = eol + 1;
  }
  const std::string what = "--update-kernels-md: " + path + ": ";
  if (begins.size() != 1 || ends.size() != 1)
    throw std::runtime_error(what + "wants the line '" + kBeginMarker + "' and later the line '" + kEndMarker +
                             "' exactly once each (found " + std::to_string(begins.size()) + " and " +
                             std::to_string(ends.size()) + "); nothing written");
  if (ends[0] < begins[0]) throw std::runtime_error(what + "the end marker comes before the begin marker; nothing written");
  const std::size_t after_begin = text.find('\n', begins[0]) + 1;
  return {text.substr(0, after_begin), text.substr(ends[0])};
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      std::string m = line.substr(line.find(':') + 1);
      while (!m.empty() && m.front() == ' ') m.erase(0, 1);
      return m;
    }
  return "unknown CPU";
}

std::string today_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d", &tm);
  return b;
}

struct EngineTimes {
  double fixed_ms = NAN, float_ms = NAN;  // thread CPU ms per frame (NAN: not measured or refused)
};

constexpr int kFrameW = 1920, kFrameH = 1080;

// ms per 1920x1080 RGB24 frame of Resampler::process (prefilter + gather) on rt-bench's
// undistortion map, 1 thread: the median of `frames` frames after one warm-up (bench_frames.h).
EngineTimes time_engine(const KernelDef& k, const CoordMap& map, const std::vector<uint8_t>& frame, int frames) {
  using engine::Arithmetic;
  using engine::PixelFormat;
  EngineTimes t;
  std::vector<uint8_t> out(engine::packed_frame_bytes(PixelFormat::kRgb24, map.width, map.height));
  for (const Arithmetic a : {Arithmetic::kFixed, Arithmetic::kFloat}) {
    try {
      engine::ResamplerOptions o;
      o.arithmetic = a;
      o.threads = 1;
      engine::Resampler r(k, PixelFormat::kRgb24, kFrameW, kFrameH, map, o);
      const auto in = engine::packed_frame(PixelFormat::kRgb24, kFrameW, kFrameH, frame.data());
      const auto dst = engine::packed_frame(PixelFormat::kRgb24, map.width, map.height, out.data());
      const double ms = qiwarp_bench::time_median(frames, [&] { r.process(in, dst); }).cpu_ms;
      (a == Arithmetic::kFixed ? t.fixed_ms : t.float_ms) = ms;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rt-quality: engine %s %s: %s\n", k.name, engine::arithmetic_name(a), e.what());
    }
  }
  return t;
}

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// The block between the markers: one row per kernel of `ks`, PSNRs averaged over `images`.
std::string kernels_md_block(const std::vector<const KernelDef*>& ks, const std::vector<std::string>& images,
                             const std::vector<Row>& rows, const std::vector<EngineTimes>& engine_ms,
                             int frames, bool fast, const std::string& crop) {
  std::ostringstream o;
  const std::string date = today_utc();
  std::string names;
  for (const auto& n : images) names += (names.empty() ? "" : ", ") + n;
  o << "\n## Quality and engine speed of every kernel\n\n"
    << "Written by `rt-quality --update-kernels-md` (bench/quality) on " << date
    << " for every kernel of rt_resample/generated/qi_kernels.h; regenerate rather than edit between the markers.\n\n"
    << "- PSNR in dB over the central disc of radius 0.4 min(W,H) (MSE pooled over channels, peak 255), double "
       "reference path, unclipped and unquantized between steps, mean over the images " << names
    << crop << (images.size() > 1 ? " (rot30x12 also per image)" : "") << ". rot30x12: 30 compounded 12° rotations about the centre; trans40: 40 compounded "
       "random translations summing to zero; fig3.12: 90 random translations in groups of 3 returning to the start. "
       "Per-image numbers and SSIM: bench/quality/results/quality.md.\n"
    << "- stable: shift gain <= 1.001, so compounding amplifies no frequency (the compounding curves: "
       "[compounding.svg](compounding.svg), `rt-quality --compounding`).\n"
    << "- fixed / float ms: milliseconds per 1920x1080 RGB24 frame in rt_resample's real-time engine "
       "(`engine::Resampler::process`, prefilter + gather) on rt-bench's undistortion map, 1 thread, thread CPU "
       "time, median of " << frames << (frames == 1 ? " frame" : " frames") << " after one warm-up, Highway target " << active_simd_target()
    << ", fixed-point and float arithmetic. Measured on " << cpu_model() << " on " << date
    << ": the times are for that machine.\n\n";
  o << "| kernel | N | W | L | d | F(d) | gain | stable | rot30x12 | trans40 | fig3.12 |";
  const bool per_image = images.size() > 1;
  if (per_image)
    for (const auto& n : images) o << " rot30x12 " << n << " |";
  o << " fixed ms | float ms |\n|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|";
  if (per_image)
    for (std::size_t i = 0; i < images.size(); ++i) o << "---:|";
  o << "---:|---:|\n";
  for (std::size_t i = 0; i < ks.size(); ++i) {
    const KernelDef& k = *ks[i];
    double rot = 0, trans = 0, fig = 0;
    std::vector<double> per;
    for (const Row& r : rows)
      if (r.k == &k) rot += r.rot.psnr, trans += r.trans.psnr, fig += r.fig.psnr, per.push_back(r.rot.psnr);
    const double n = double(per.size());
    o << "| " << k.name << " | " << k.degree << " | " << k.support << " | " << k.order << " | "
      << (k.d > 0 ? fmt("%.6g", k.d) : "-") << " | " << (k.d > 0 ? fmt("%.4e", k.F) : "-") << " | "
      << fmt("%.4f", k.shift_gain) << " | " << (stable(k) ? "yes" : "no") << " | " << fmt("%.2f", rot / n) << " | "
      << (fast ? "-" : fmt("%.2f", trans / n)) << " | " << (fast ? "-" : fmt("%.2f", fig / n)) << " |";
    if (per_image)
      for (double p : per) o << " " << fmt("%.2f", p) << " |";
    o << " " << fmt("%.2f", engine_ms[i].fixed_ms) << " | " << fmt("%.2f", engine_ms[i].float_ms) << " |\n";
  }
  o << "\n";
  return o.str();
}

// ---- --compounding ---------------------------------------------------------------------------

std::vector<const KernelDef*> compounding_default_kernels() {
  std::vector<const KernelDef*> out;
  for (const KernelDef& k : all_kernels()) {
    bool pick = std::strncmp(k.name, "sacht-", 6) == 0;
    for (const char* b : kCompoundingBaselines) pick = pick || std::strcmp(k.name, b) == 0;
    if (pick) out.push_back(&k);
  }
  return out;
}

// Compounding curves (PSNR against the number of steps n) of `image` as SVG.
std::string compounding_svg(const std::vector<const KernelDef*>& ks, const std::vector<int>& steps,
                            const std::vector<quality::Score>& scores, const std::string& image, double cap,
                            double floor) {
  quality::LinePlot plot;
  plot.title = "Compounding on " + image + ": n rotations by 360/n degrees about the centre, PSNR (dB) vs the input";
  plot.x_label = "n (steps of one full turn, log scale)";
  plot.log_x = true;
  plot.x_min = *std::min_element(steps.begin(), steps.end());
  plot.x_max = *std::max_element(steps.begin(), steps.end());
  for (double t : {1, 2, 3, 5, 10, 20, 30, 50, 100, 200, 500, 1000})
    if (t >= plot.x_min && t <= plot.x_max) plot.x_ticks.push_back(t);
  plot.y_cap = cap;
  plot.y_floor = floor;
  plot.notes = {kStableNote, kUnstableNote};
  // Which n went off the chart (n = 1, 2 map pixels onto pixels: an interpolating kernel is exact).
  std::string above, below;
  for (std::size_t j = 0; j < steps.size(); ++j) {
    bool a = false, b = false;
    for (std::size_t i = 0; i < ks.size(); ++i) {
      const double v = scores[i * steps.size() + j].psnr;
      a = a || v > cap;
      b = b || !(v >= floor);
    }
    if (a) above += (above.empty() ? "" : ",") + std::to_string(steps[j]);
    if (b) below += (below.empty() ? "" : ",") + std::to_string(steps[j]);
  }
  char note[256];
  if (!above.empty()) {
    std::snprintf(note, sizeof note, "> %g dB drawn at %g (n = %s)", cap, cap, above.c_str());
    plot.notes.push_back(note);
  }
  if (!below.empty()) {
    std::snprintf(note, sizeof note, "< %g dB drawn at %g (n = %s)", floor, floor, below.c_str());
    plot.notes.push_back(note);
  }
  for (std::size_t i = 0; i < ks.size(); ++i) {
    quality::Series s{gain_label(*ks[i]), {}, !stable(*ks[i])};
    for (std::size_t j = 0; j < steps.size(); ++j) {
      const double v = scores[i * steps.size() + j].psnr;  // NaN: the image overflowed, drawn at the floor
      s.points.emplace_back(steps[j], std::isnan(v) ? -HUGE_VAL : v);
    }
    plot.series.push_back(std::move(s));
  }
  return svg_line_plot(plot);
}

using NamedImages = std::vector<std::pair<std::string, Image<double>>>;

// The images (a bad one fails before the folder is made), then the output folder, checked to take
// files, and the interrupt cleanup of the temporary files.
NamedImages load_and_prepare(const std::vector<std::string>& image_paths, int crop_w, int crop_h,
                             const std::string& out_dir, const std::string& first_output) {
  NamedImages imgs;
  for (const auto& path : image_paths) imgs.emplace_back(base_name(path), quality::load_image(path, crop_w, crop_h));
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error("cannot create " + out_dir + ": " + ec.message());
  cli::check_output_folder(first_output);
  cli::install_interrupt_cleanup();
  return imgs;
}

int run_compounding(const std::vector<const KernelDef*>& ks, const NamedImages& imgs, const std::vector<int>& steps,
                    const std::string& out_dir, int threads) {
  const auto t_all = std::chrono::steady_clock::now();
  std::ostringstream csv;
  csv << "kernel,image,steps,degrees,psnr_db,ssim,shift_gain,stable\n";
  std::vector<std::pair<std::string, std::string>> files;
  const int S = int(steps.size()), K = int(ks.size());
  for (const auto& named : imgs) {
    // (no structured binding: C++17 lambdas cannot capture one, and clang enforces it)
    const std::string& name = named.first;
    const auto& img = named.second;
    // Largest n first: the long tasks start early and the threads finish together.
    std::vector<quality::Score> scores(std::size_t(K) * S);
    std::vector<double> task_s(scores.size());
    parallel_for(K * S, threads, [&](int t) {
      const int i = t % K, j = S - 1 - t / K;
      const double c0 = qiwarp_bench::thread_cpu_ms();  // the task runs on this thread only
      scores[std::size_t(i) * S + j] = quality::full_turn_rotations(img, *ks[i], steps[j]);
      task_s[std::size_t(i) * S + j] = (qiwarp_bench::thread_cpu_ms() - c0) * 1e-3;
    });
    char buf[512];
    for (int i = 0; i < K; ++i) {
      double secs = 0;
      std::string line;
      for (int j = 0; j < S; ++j) {
        const quality::Score& s = scores[std::size_t(i) * S + j];
        secs += task_s[std::size_t(i) * S + j];
        std::snprintf(buf, sizeof buf, "%s,%s,%d,%.17g,%.6f,%.6f,%.6f,%s\n", ks[i]->name, name.c_str(), steps[j],
                      360.0 / steps[j], s.psnr, s.ssim, ks[i]->shift_gain, stable(*ks[i]) ? "yes" : "no");
        csv << buf;
        std::snprintf(buf, sizeof buf, " %d:%.1f", steps[j], s.psnr);
        line += buf;
      }
      std::fprintf(stderr, "rt-quality: %-26s %-10s%s (%.1f CPU-s)\n", ks[i]->name, name.c_str(), line.c_str(), secs);
    }
    files.emplace_back(out_dir + "/compounding_" + name + ".svg", compounding_svg(ks, steps, scores, name, 60, 0));
  }
  files.emplace(files.begin(), out_dir + "/compounding.csv", csv.str());
  cli::write_files_atomically(files);
  std::fprintf(stderr, "rt-quality: wrote %s/compounding.csv, compounding_*.svg (%.1f s, %d threads)\n",
               out_dir.c_str(), seconds_since(t_all), threads);
  return 0;
}

int run(int argc, char** argv) {
  namespace cli = rt_resample::cli;
  std::string images = std::string(kSkimage) + "astronaut.png," + kSkimage + "camera.png," + kSkimage + "chelsea.png";
  std::string kernels, out_dir = "quality-results", kernels_md, steps_text = kDefaultSteps;
  std::string compounding_images = std::string(kSkimage) + "chelsea.png";
  bool fast = false, compare = false, overwrite = false, compounding = false, images_given = false;
  int threads = 2, engine_frames = 10, crop_w = 0, crop_h = 0;
  std::vector<std::string> compared;
  cli::Parser p("rt-quality",
                "rt-quality [--images A.png,B.png] [--kernels all|k1,k2] [--out DIR] [--fast] [--update-kernels-md FILE]\n"
                "rt-quality --compounding[=A.png,..] [--kernels all|k1,k2] [--steps 1,2,..] [--out DIR]\n"
                "rt-quality --compare REFERENCE IMAGE   (prints PSNR and SSIM of IMAGE over the disc)",
                kAbout);
  p.text("--images", "A.png,B.png", "input images (default: python3-skimage's astronaut, camera and chelsea)",
         [&](const std::string& v) { images = v, images_given = true; })
      .text("--kernels,--kernel", "all|k1,k2",
            "kernels by name (rt-warp --list-kernels); default all, with --compounding every sacht-* kernel and "
            "bspline1, bspline3, omoms3, omoms5, keys (those present)",
            &kernels)
      .text("--out", "DIR", "output folder (created)", &out_dir)
      .flag("--fast", "run only rot30x12 and half4", &fast)
      .integer("--threads", "N", "worker threads for the experiments (the output does not depend on it)", &threads,
               1, 256)
      .text("--crop", "WxH", "use the central WxH of every image (e.g. for a quick test)",
            [&](const std::string& s) {
              char tail = 0;
              if (std::sscanf(s.c_str(), "%dx%d%c", &crop_w, &crop_h, &tail) != 2 || crop_w < 16 || crop_h < 16)
                throw std::invalid_argument("wants WxH with W, H >= 16, got '" + s + "'");
            })
      .add({{"--compounding"}, cli::Option::Arg::kOptional, "A.png,..",
            "instead of the experiments: the compounding curves on each image (default: python3-skimage's "
            "chelsea)",
            "",
            [&](const std::optional<std::string>& v) {
              compounding = true;
              if (v) compounding_images = *v;
            }})
      .text("--steps", "n1,n2,..", "the step counts n of --compounding, 1..1000", &steps_text)
      .text("--update-kernels-md", "FILE",
            "also write the kernel table into FILE (normally docs/kernels/kernels.md) between its rt-quality "
            "markers; FILE without them: error, nothing written",
            &kernels_md)
      .integer("--engine-frames", "N", "frames timed per kernel and arithmetic for --update-kernels-md (0: none)",
               &engine_frames, 0, 1000)
      .flag("--overwrite", cli::kOverwriteHelp, &overwrite)
      .flag("--compare", "instead of the experiments: PSNR and SSIM of IMAGE against REFERENCE", &compare)
      .positional("REFERENCE IMAGE", "the two images of --compare",
                  [&](const std::string& v) { compared.push_back(v); }, true);
  if (auto rc = p.parse(argc, argv)) return *rc;
  if (!compare && !compared.empty()) return p.usage_error("unexpected argument '" + compared.front() + "'");
  if (compare) {
    if (compared.size() != 2) return p.usage_error("--compare needs REFERENCE and IMAGE");
    const std::string &ref = compared[0], &img = compared[1];
    const Image<double> r = quality::load_image(ref, 0, 0), t = quality::load_image(img, 0, 0);
    if (r.width() != t.width() || r.height() != t.height() || r.channels() != t.channels())
      throw std::runtime_error("--compare: " + ref + " and " + img + " differ in size or channels");
    std::printf("psnr_db %.6f\nssim %.6f\n", psnr_disc(r.view(), t.view()), ssim_disc(r.view(), t.view()));
    return 0;
  }
  if (compounding && !kernels_md.empty()) return p.usage_error("--compounding and --update-kernels-md are separate runs");
  if (compounding && images_given) return p.usage_error("--compounding takes its images as its value (--compounding=A.png,..)");
  std::vector<const KernelDef*> ks;
  if (kernels.empty() && compounding) {
    ks = compounding_default_kernels();
  } else if (kernels.empty() || kernels == "all") {
    for (const KernelDef& k : all_kernels()) ks.push_back(&k);
  } else {
    for (const auto& n : cli::split_list(kernels)) {
      const KernelDef* k = find_kernel(n);
      if (!k) return p.usage_error("--kernels: unknown kernel '" + n + "' (have: all, " + kernel_names() + ")");
      ks.push_back(k);
    }
  }
  if (ks.empty()) throw std::invalid_argument("no kernels in this build");
  std::vector<int> steps;
  for (const auto& s : cli::split_list(steps_text)) {
    try {
      steps.push_back(int(cli::parse_integer(s, 1, 1000)));
    } catch (const std::invalid_argument& e) {
      return p.usage_error(std::string("--steps: ") + e.what());
    }
  }
  if (steps.empty()) return p.usage_error("--steps: no step count");
  // Before any work: the outputs are no input and, without --overwrite, do not exist; the folder
  // (created with std::filesystem, not a shell) takes files.
  const std::vector<std::string> image_paths = cli::split_list(compounding ? compounding_images : images);
  if (image_paths.empty()) return p.usage_error("no images");
  std::vector<std::string> outputs;
  if (compounding) {
    outputs.push_back(out_dir + "/compounding.csv");
    for (const auto& path : image_paths) outputs.push_back(out_dir + "/compounding_" + base_name(path) + ".svg");
  } else {
    outputs = {out_dir + "/quality.csv", out_dir + "/quality.md"};
    if (!fast)
      for (const auto& path : image_paths) outputs.push_back(out_dir + "/fig3_12_" + base_name(path) + ".svg");
  }
  try {
    cli::check_outputs(outputs, image_paths, overwrite);
  } catch (const cli::UsageError& e) {
    return p.usage_error(e.what());
  }
  if (!kernels_md.empty()) {  // FILE is updated in place: it must exist, hold the markers and be writable
    split_at_markers(kernels_md);
    cli::check_output_folder(kernels_md);
  }
  const NamedImages imgs = load_and_prepare(image_paths, crop_w, crop_h, out_dir, outputs.front());
  if (compounding) return run_compounding(ks, imgs, steps, out_dir, threads);

  const auto t_all = std::chrono::steady_clock::now();
  std::vector<Row> rows(ks.size() * imgs.size());
  parallel_for(int(rows.size()), threads, [&](int t) {
    const KernelDef* k = ks[std::size_t(t) / imgs.size()];
    const auto& [name, img] = imgs[std::size_t(t) % imgs.size()];
    const auto t0 = std::chrono::steady_clock::now();
    Row& r = rows[std::size_t(t)];
    r.k = k;
    r.image = name;
    r.rot = quality::compounded_rotations(img, *k);
    r.half = quality::half_pixel_translations(img, *k);
    if (!fast) {
      r.trans = quality::compounded_translations(img, *k);
      r.curve = quality::roundtrip_translations(img, *k);
      r.fig = r.curve.back();
    }
    std::fprintf(stderr, "rt-quality: %-26s %-10s rot30x12 %6.2f dB  half4 %6.2f dB%s (%.1f s)\n", k->name,
                 name.c_str(), r.rot.psnr, r.half.psnr,
                 fast ? "" : ("  trans40 " + std::to_string(r.trans.psnr).substr(0, 5) + " dB  fig3.12 " +
                              std::to_string(r.fig.psnr).substr(0, 5) + " dB").c_str(),
                 seconds_since(t0));
  });
  const double experiments_s = seconds_since(t_all);

  std::ostringstream csv, md;
  csv << "kernel,image,experiment,step,psnr_db,ssim\n";
  md << "# Resampling quality (double reference path)\n\n"
        "PSNR in dB over the central disc of radius 0.4 min(W,H) (MSE pooled over channels, peak 255, "
        "unclipped float result), SSIM over the same disc.\n\n"
        "| kernel | image | rot 30x12 PSNR | SSIM | trans 40 PSNR | SSIM | Fig 3.12 (90) PSNR | SSIM | half-pixel x4 PSNR | SSIM |\n"
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  char buf[512];
  for (const Row& r : rows) {
    auto cell = [&](const quality::Score& s, bool have) {
      if (!have) return std::string("| - | - ");
      std::snprintf(buf, sizeof buf, "| %.2f | %.4f ", s.psnr, s.ssim);
      return std::string(buf);
    };
    md << "| " << r.k->name << " | " << r.image << " " << cell(r.rot, true) << cell(r.trans, !fast)
       << cell(r.fig, !fast) << cell(r.half, true) << "|\n";
    auto line = [&](const char* e, int step, const quality::Score& s) {
      std::snprintf(buf, sizeof buf, "%s,%s,%s,%d,%.6f,%.6f\n", r.k->name, r.image.c_str(), e, step, s.psnr, s.ssim);
      csv << buf;
    };
    line("rot30x12", 30, r.rot);
    line("half4", 4, r.half);
    if (!fast) {
      line("trans40", 40, r.trans);
      for (std::size_t i = 0; i < r.curve.size(); ++i) line("fig3.12", int(3 * (i + 1)), r.curve[i]);
    }
  }
  // All files or none (rt_resample/atomic_output.h).
  std::vector<std::pair<std::string, std::string>> files{{outputs[0], csv.str()}, {outputs[1], md.str()}};
  for (const auto& [name, img] : imgs) {
    std::string svg = svg_text(rows, name);
    if (!svg.empty()) files.emplace_back(out_dir + "/fig3_12_" + name + ".svg", std::move(svg));
  }
  if (!kernels_md.empty()) {
    // The engine times, one kernel after another on this thread (the experiments are done).
    const auto t_engine = std::chrono::steady_clock::now();
    std::vector<EngineTimes> engine_ms(ks.size());
    if (engine_frames > 0) {
      const CoordMap map = qiwarp_bench::make_map("undistort", kFrameW, kFrameH);
      const std::vector<uint8_t> frame = qiwarp_bench::make_frame(engine::PixelFormat::kRgb24, kFrameW, kFrameH);
      for (std::size_t i = 0; i < ks.size(); ++i) {
        engine_ms[i] = time_engine(*ks[i], map, frame, engine_frames);
        std::fprintf(stderr, "rt-quality: engine %-26s fixed %s ms  float %s ms per 1920x1080 RGB24 frame\n",
                     ks[i]->name, fmt("%.2f", engine_ms[i].fixed_ms).c_str(), fmt("%.2f", engine_ms[i].float_ms).c_str());
      }
    }
    std::vector<std::string> names;
    for (const auto& im : imgs) names.push_back(im.first);
    // FILE is read again now, so that edits outside the markers during the run are kept.
    const Splice s = split_at_markers(kernels_md);
    files.emplace_back(kernels_md, s.before + kernels_md_block(ks, names, rows, engine_ms, engine_frames, fast,
                                                     crop_w ? " (central " + std::to_string(crop_w) + "x" +
                                                                  std::to_string(crop_h) + " crops)"
                                                            : "") + s.after);
    std::fprintf(stderr, "rt-quality: engine timing %.1f s\n", seconds_since(t_engine));
  }
  cli::write_files_atomically(files);
  std::fprintf(stderr, "rt-quality: wrote %s/quality.md, quality.csv%s%s (experiments %.1f s on %d threads, total %.1f s)\n",
               out_dir.c_str(), fast ? "" : ", fig3_12_*.svg", kernels_md.empty() ? "" : (", " + kernels_md).c_str(),
               experiments_s, threads, seconds_since(t_all));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "rt-quality: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rt-quality: error: %s\n", e.what());
    return 1;
  }
}
