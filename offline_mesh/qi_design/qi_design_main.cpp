// qi-design: reproduces the thesis's quasi-interpolator optimization (ch. III) and writes the
// kernels rt_resample uses, rt_resample/generated/qi_kernels.{h,json}. See docs/qi_design.md.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "qi_design/baseline_kernels.h"
#include "qi_design/kernel_plots.h"
#include "qi_design/kernel_set.h"
#include "qi_design/objective.h"
#include "qi_design/optimize_quasi_interpolator.h"
#include "qi_design/optimize_stable_measured.h"
#include "qi_design/write_kernel_files.h"
#include "rt_resample/atomic_output.h"
#include "rt_resample/cli.h"
#if QI_DESIGN_HAVE_MEASURED
#include "training_rotations.h"
#endif

namespace {

const char kAbout[] =
    "Reproduces the thesis's quasi-interpolator optimization (ch. III): for each degree N it\n"
    "minimizes F(d) = int_0^d E(w)/w^2 dw over the symmetric generators phi in {N, N+1, R=-1, L=1}\n"
    "and a symmetric prefilter, by deterministic multi-start Nelder-Mead, and binary-searches the\n"
    "largest admissible d (overshoot <= 1.0025 in band, |phi_qi^| <= 0.025 for |w| >= 3/4 when\n"
    "N >= 2, stable prefilter). It emits the optimized kernels with the baselines and the thesis's\n"
    "published kernels in rt_resample's KernelDef format. Without --out-dir or --regenerate nothing\n"
    "is written: it prints the table (a dry run).";

struct Options {
  std::string out_dir, plots_dir;
  bool regenerate = false, optimize = true, quiet = false, fast = false, continuous = false, overwrite = false;
  std::vector<int> degrees = {1, 2, 3, 4, 5};
  std::vector<int> stable_degrees = {1, 2, 3};
  bool stable_degrees_given = false;
  int starts = 40, threads = 2, bisection = 9, ifir_taps = 5, fir_taps = 1;
  unsigned long long seed = 20150601;
  double fixed_d = 0;
#if QI_DESIGN_HAVE_MEASURED
  std::string stable_objective = "measured";
#else
  std::string stable_objective = "compounding";  // built without bench/quality (CMakeLists.txt)
#endif
  std::vector<std::string> training_images;  // empty: qi_design_tool::default_training_images()
  int training_crop = 192;
  bool nondefault_search = false;
};

[[noreturn]] void usage_error(const std::string& msg) {
  std::fprintf(stderr, "qi-design: %s (see --help)\n", msg.c_str());
  std::exit(2);
}

// A --degrees style list: comma-separated degrees 1..5, each once (every item, also an empty one,
// is a degree); "none" for the empty list.
std::function<void(const std::string&)> degree_list(std::vector<int>* out) {
  return [out](const std::string& v) {
    out->clear();
    if (v == "none") return;
    std::size_t b = 0;
    for (;;) {
      const std::size_t e = v.find(',', b);
      const std::string item = v.substr(b, e == std::string::npos ? std::string::npos : e - b);
      const int d = static_cast<int>(rt_resample::cli::parse_integer(item, 1, 5));
      for (int x : *out)
        if (x == d) throw std::invalid_argument("lists " + item + " twice");
      out->push_back(d);
      if (e == std::string::npos) break;
      b = e + 1;
    }
  };
}

bool is_dir(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Whether the run designs a stable kernel of degree >= 2 by stage 3 (the measured objective).
bool runs_stage3(const Options& o) {
  return o.optimize && o.stable_objective == "measured" &&
         std::any_of(o.stable_degrees.begin(), o.stable_degrees.end(), [](int d) { return d >= 2; });
}

Options parse(int argc, char** argv) {
  namespace cli = rt_resample::cli;
  Options o;
  long long seed = static_cast<long long>(o.seed);
  const Options defaults;
  auto odd_width = [](bool zero_ok, int* target) {
    return [=](const std::string& v) {
      const int k = static_cast<int>(cli::parse_integer(v, 0, 17));
      if (k % 2 == 0 && !(zero_ok && k == 0))
        throw std::invalid_argument(std::string("needs an odd width") + (zero_ok ? " or 0" : "") + ", got '" + v + "'");
      *target = k;
    };
  };
  cli::Parser p("qi-design", "qi-design [options]", kAbout);
  p.section("output")
      .text("--out-dir", "DIR", "write qi_kernels.h and qi_kernels.json into the existing directory DIR", &o.out_dir)
      .flag("--regenerate",
            "write them into the source tree's rt_resample/generated/ (the qi-kernels CMake target); refused "
            "with --fast or a non-default search",
            &o.regenerate)
      .text("--plots", "DIR", "also write SVG plots and kernels.md (the docs/kernels/ material) into DIR",
            &o.plots_dir)
      .flag("--overwrite", cli::kOverwriteHelp, &o.overwrite)
      .flag("--quiet", "no progress lines", &o.quiet)
      .section("search")
      .text("--degrees", "LIST", "comma-separated degrees to optimize, from 1..5", degree_list(&o.degrees), "1,2,3,4,5")
      .text("--stable-degrees", "LIST",
            "degrees (of --degrees) that also get a '-stable' kernel, optimized under shift_gain <= 1 + 1e-3 "
            "(section 3.5.1), or 'none'",
            [&](const std::string& v) {
              degree_list(&o.stable_degrees)(v);
              o.stable_degrees_given = true;
            },
            "1,2,3 of --degrees")
      .text("--stable-objective", "OBJ",
            "what the '-stable' kernels of degree >= 2 minimize: 'measured' (the mean PSNR of 30 "
            "compounded 12-degree rotations of the training images, each generator with its largest "
            "stable width-5 IFIR + width-5 FIR prefilter; docs/qi_design.md \"Stage 3\"), 'compounding' "
            "(the model C_30 of compounded rotations and translations, compounding_error.h) or 'F' "
            "(F(d), as the linear always does)",
            [&](const std::string& v) {
              if (v != "measured" && v != "compounding" && v != "F")
                usage_error("--stable-objective must be 'measured', 'compounding' or 'F'");
#if !QI_DESIGN_HAVE_MEASURED
              if (v == "measured")
                usage_error("this qi-design was built without bench/quality (QIWARP_BUILD_BENCH or QIWARP_BUILD_PLATFORM off): no 'measured'");
#endif
              o.stable_objective = v;
            },
            defaults.stable_objective)
      .text("--training-images", "LIST",
            "comma-separated PNG/JPEG files for --stable-objective measured (default: python3-skimage's "
            "coffee, motorcycle_left, coins, moon, brick, ihc; not the quality bench's images)",
            [&](const std::string& v) {
              o.training_images.clear();
              std::size_t b = 0;
              for (;;) {
                const std::size_t e = v.find(',', b);
                const std::string item = v.substr(b, e == std::string::npos ? std::string::npos : e - b);
                if (item.empty()) throw std::invalid_argument("has an empty item");
                o.training_images.push_back(item);
                if (e == std::string::npos) break;
                b = e + 1;
              }
            })
      .integer("--training-crop", "N", "central N x N crop of every training image", &o.training_crop, 32, 4096)
      .flag("--no-optimize", "emit only the baselines and the published kernels", [&] { o.optimize = false; })
      .integer("--starts", "N", "Nelder-Mead starts per bandwidth", &o.starts, 1, 100000)
      .integer("--seed", "S", "seed of the deterministic start stream", &seed, 0, 1LL << 62)
      .integer("--threads", "T", "worker threads", &o.threads, 1, 256)
      .text("--d", "D", "optimize at this fixed bandwidth in (0, 0.5] instead of the binary search",
            [&](const std::string& v) { o.fixed_d = cli::parse_number(v, {0, 0.5, true, false}); })
      .integer("--bisection", "K", "binary-search steps (9: d to 0.5/2^9)", &o.bisection, 0, 40)
      .text("--ifir-taps", "K", "IFIR width, odd, 0 for none (5: the thesis's choice)",
            odd_width(true, &o.ifir_taps), std::to_string(o.ifir_taps))
      .text("--fir-taps", "K", "FIR width, odd (1: no FIR part); with --ifir-taps 0 a pure FIR",
            odd_width(false, &o.fir_taps), std::to_string(o.fir_taps))
      .flag("--continuous", "require a continuous generator (regularity R = 0 instead of -1)", &o.continuous)
      .flag("--fast", "8 starts, 5 bisection steps, looser Nelder-Mead tolerances (tests)", &o.fast)
      .epilog("Exit status: 0 success, 1 failure during the run (nothing is overwritten), 2 bad usage.");
  if (auto rc = p.parse(argc, argv)) std::exit(*rc);
  o.seed = static_cast<unsigned long long>(seed);
  // A non-default search may not overwrite the committed files (--regenerate).
  // Without --stable-degrees: the default's degrees that --degrees has (--degrees 2: 2 only).
  if (!o.stable_degrees_given)
    o.stable_degrees.erase(std::remove_if(o.stable_degrees.begin(), o.stable_degrees.end(),
                                          [&](int d) {
                                            return std::find(o.degrees.begin(), o.degrees.end(), d) ==
                                                   o.degrees.end();
                                          }),
                           o.stable_degrees.end());
  for (int d : o.stable_degrees)
    if (std::find(o.degrees.begin(), o.degrees.end(), d) == o.degrees.end())
      usage_error("--stable-degrees lists " + std::to_string(d) + ", which --degrees does not");
  o.nondefault_search = o.continuous || o.degrees != defaults.degrees || o.stable_degrees != defaults.stable_degrees || o.starts != defaults.starts ||
                        o.seed != defaults.seed || o.bisection != defaults.bisection ||
                        o.ifir_taps != defaults.ifir_taps || o.fir_taps != defaults.fir_taps || o.fixed_d > 0 ||
                        o.stable_objective != defaults.stable_objective || !o.training_images.empty() ||
                        o.training_crop != defaults.training_crop;
  if (o.ifir_taps == 0 && o.fir_taps == 1) usage_error("--ifir-taps 0 needs --fir-taps > 1 (a filter to optimize)");
  if ((!o.training_images.empty() || o.training_crop != defaults.training_crop) && o.stable_objective != "measured")
    usage_error("--training-images and --training-crop belong to --stable-objective measured");
  if (runs_stage3(o) && o.ifir_taps == 0)
    usage_error("--stable-objective measured needs an IFIR (--ifir-taps >= 3): stage 3 fits a FIR part in front of it");
  if (o.regenerate && !o.out_dir.empty()) usage_error("--regenerate and --out-dir exclude each other");
  if (o.regenerate && (o.fast || o.nondefault_search || !o.optimize))
    usage_error("--regenerate writes the committed files: only with the default full search");
#if !QI_DESIGN_HAVE_MEASURED
  if (o.regenerate)
    usage_error("--regenerate needs the stable kernels' stage 3, which this build lacks (QIWARP_BUILD_BENCH or QIWARP_BUILD_PLATFORM off)");
#endif
  if (o.regenerate) o.out_dir = std::string(QI_DESIGN_SOURCE_ROOT) + "/rt_resample/generated";
  if (!o.out_dir.empty() && !is_dir(o.out_dir)) usage_error("output directory '" + o.out_dir + "' does not exist");
  if (!o.plots_dir.empty() && !is_dir(o.plots_dir)) usage_error("plot directory '" + o.plots_dir + "' does not exist");
  // Before the search: existing outputs are kept unless --overwrite.
  std::vector<std::string> outputs;
  if (!o.out_dir.empty()) outputs = {o.out_dir + "/qi_kernels.h", o.out_dir + "/qi_kernels.json"};
  if (!o.plots_dir.empty()) {
    outputs.push_back(o.plots_dir + "/kernels.md");
    for (const std::string& deg : qi_design::kernel_figure_names()) outputs.push_back(o.plots_dir + "/" + deg + ".svg");
  }
  try {
    cli::check_outputs(outputs, {}, o.overwrite);
  } catch (const cli::UsageError& e) {
    usage_error(e.what());
  }
  for (const std::string& out : outputs) {
    try {
      cli::check_output_folder(out);  // a read-only folder fails now, not after the search
    } catch (const cli::OutputError& e) {
      std::fprintf(stderr, "qi-design: error: %s\n", e.what());
      std::exit(1);
    }
  }
  cli::install_interrupt_cleanup();
  return o;
}

// The IFIR floor of the quartic and quintic (SearchOptions::min_ifir): a prefilter gain of at
// most 8, which keeps them usable by the engine's streaming and fixed-point prefilters.
constexpr double kMinIfirHighDegree = 0.125;

const char* degree_name(int n) {
  static const char* const names[] = {"", "linear", "quadratic", "cubic", "quartic", "quintic"};
  return names[n];
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace qi_design;
  const Options opt = parse(argc, argv);
  auto log = [&](const std::string& s) {
    if (!opt.quiet) std::fprintf(stderr, "[qi-design] %s\n", s.c_str());
  };
  try {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<KernelRecord> records;
    char line[256];
#if QI_DESIGN_HAVE_MEASURED
    // Stage 3's training images, read before any search: a missing file fails in a second, not
    // after the unconstrained searches.
    std::unique_ptr<qi_design_tool::TrainingRotations> training;
    if (runs_stage3(opt)) {
      training = std::make_unique<qi_design_tool::TrainingRotations>(
          opt.training_images.empty() ? qi_design_tool::default_training_images() : opt.training_images,
          opt.training_crop, opt.threads);
      std::snprintf(line, sizeof line, "stage 3: %zu training images, central %d x %d crops", training->size(),
                    opt.training_crop, opt.training_crop);
      log(line);
    }
#endif
    for (const auto& k : baseline_kernels()) records.push_back(derive_kernel_record(k, "baseline"));
    for (const auto& k : published_kernels()) records.push_back(derive_kernel_record(k, "published"));
    std::snprintf(line, sizeof line, "derived %zu baseline and published kernels in %.2f s", records.size(), seconds_since(t0));
    log(line);

    if (opt.optimize)
      for (int n : opt.degrees)
        for (bool stable : {false, true}) {
          if (stable && std::find(opt.stable_degrees.begin(), opt.stable_degrees.end(), n) == opt.stable_degrees.end())
            continue;
          const auto t1 = std::chrono::steady_clock::now();
          SearchOptions s;
          s.name = std::string("sacht-") + degree_name(n);
          if (opt.ifir_taps != 5 || opt.fir_taps != 1)
            s.name += "-ifir" + std::to_string(opt.ifir_taps) + "-fir" + std::to_string(opt.fir_taps);
          if (opt.continuous) s.name += "-c0";
          if (stable) {
            // The same objective at the unconstrained twin's bandwidth (just designed: the loop
            // runs it first), under the constraint; smaller d only if that is not admissible.
            // The thesis's rule (the largest admissible d) would trade the low band for
            // bandwidth: the constraint keeps large-d optima admissible (a fast-mode cubic went
            // to d = 0.48 with F(0.34) 100x the unconstrained one's).
            s.name += "-stable";
            s.max_shift_gain = kStableShiftGain;
            s.d_max = records.back().kernel.d;
            s.seeds = {records.back().kernel};  // (with --d: the twin at that d)
          }
          s.degree = n;
          s.continuous = opt.continuous;
          s.ifir_half = opt.ifir_taps / 2;
          s.fir_half = opt.fir_taps / 2;
          s.starts = opt.fast ? std::min(opt.starts, 8) : opt.starts;
          s.seed = opt.seed;
          s.threads = opt.threads;
          s.bisection_steps = opt.fast ? std::min(opt.bisection, 5) : opt.bisection;
          if (opt.fast) s.nelder_mead.f_tolerance = 1e-10, s.nelder_mead.max_evaluations = 6000;
          s.progress = log;
          // The penalized search costs ~10x per start (and 2-core CI machines regenerate nothing,
          // but developers do): 8 random starts (of 40) plus the unconstrained twin as a seed,
          // which is where the best stable cubic comes from.
          if (stable) s.starts = std::max(1, s.starts / 5);
          // Quartic and quintic: the taps by Nelder-Mead, the generator exactly (variable
          // projection, optimize_quasi_interpolator.h); a 2-D (IFIR) search needs fewer starts.
          if (n >= 4 && !stable) {
            s.project_generator = true;
            s.min_ifir = kMinIfirHighDegree;
            s.starts = std::max(1, s.starts / 8);
          }
          // The random starts never come near the thesis's published optimum: it is reached, not
          // used (the published cubic is truncated, so there is nothing to exclude for N = 3).
          if (n == 1 && !stable) s.excluded = {sacht_published_linear()};
          if (n == 2 && !stable) s.excluded = {sacht_published_quadratic()};
          QuasiInterpolator k;
          if (opt.fixed_d > 0) {
            const std::vector<LocalOptimum> r = minimize_F(s, opt.fixed_d);
            k = r.front().kernel;
          } else {
            k = design_quasi_interpolator(s).kernel;
          }
          if (stable && opt.stable_objective == "compounding" && n >= 2) {
            // Second stage: the compounding model from the F-optimal stable kernel and the twin plus
            // a few random starts (the model is multimodal: the committed cubic's six starts ended
            // between -9.2 and -5.2 dB of it). The kernel keeps the first stage's d: F(d) is
            // reported there. Not for the linear: every stage-2 linear tried gained 0.35-0.38 dB
            // on the rotations but fell below linear interpolation on Fig. 3.12 on some image
            // (docs/qi_design.md, "What the guarantee costs").
            std::snprintf(line, sizeof line, "%s: F-optimal stable kernel F(d) = %.9e at d = %.5f; now the compounding model",
                          s.name.c_str(), objective_F(k, k.d), k.d);
            log(line);
            SearchOptions c = s;
            c.compounding_objective = true;
            c.seeds = {k, records.back().kernel};
            c.starts = std::max(1, s.starts / 2);
            c.d_max = k.d;
            k = opt.fixed_d > 0 ? minimize_F(c, opt.fixed_d).front().kernel : design_quasi_interpolator(c).kernel;
          }
#if QI_DESIGN_HAVE_MEASURED
          if (stable && opt.stable_objective == "measured" && n >= 2) {
            // Stage 3 (instead of the model's stage 2): the measured rotations on training images,
            // over the generator, each with its largest stable IFIR-FIR prefilter, from the
            // unconstrained twin's generator and the F-optimal stable one. The model ranks the
            // committed stage-2 cubic level with the unconstrained one but it measured 0.20 dB
            // below it; this stage measures what the goal is stated in (docs/qi_design.md).
            MeasuredSearchOptions m;
            m.evaluations = opt.fast ? 12 : 150;
            m.continuous = opt.continuous;
            m.ifir_half = opt.ifir_taps / 2;  // >= 1: refused with --ifir-taps 0 (parse)
            m.fir_half = std::max(2, opt.fir_taps / 2);  // at least the width-5 FIR part stage 3 needs
            m.progress = log;
            QuasiInterpolator twin = records.back().kernel;
            twin.name = k.name;
            twin.d = k.d;
            const MeasuredSearchResult r = optimize_stable_measured(
                {twin, k}, [&](const QuasiInterpolator& c) { return -training->mean_psnr(c); }, m);
            std::snprintf(line, sizeof line, "%s: stage 3 training rot30x12 %.3f dB (best start %.3f), %d evaluations",
                          s.name.c_str(), -r.objective, -r.start_objective, r.evaluations);
            log(line);
            k = r.kernel;
          }
#endif
          records.push_back(derive_kernel_record(k, "optimized"));
          const KernelRecord& r = records.back();
          std::snprintf(line, sizeof line, "%s: d = %.5f, F(d) = %.9e, %s, shift gain %.6f, %.1f s", s.name.c_str(),
                        k.d, r.F, r.admissibility.admissible ? "admissible" : "NOT admissible", r.shift.gain,
                        seconds_since(t1));
          log(line);
        }

    std::printf("%-26s %2s %2s %5s %7s %13s %13s %13s %11s %4s %7s\n", "kernel", "N", "W", "order", "d",
                "F(d)", "F(0.34)", "F(0.5)", "C_asymp", "adm", "gain");
    for (const KernelRecord& r : records)
      std::printf("%-26s %2d %2d %5d %7.5f %13.6e %13.6e %13.6e %11.4e %4s %7.4f\n", r.kernel.name.c_str(),
                  r.kernel.degree, r.kernel.support, r.order, r.kernel.d, r.F, r.F_at[0].second, r.F_at[2].second,
                  r.asymptotic_constant, r.admissibility.admissible ? "yes" : "no", r.shift.gain);
    // Every file of the run, all or none (rt_resample/atomic_output.h).
    std::vector<std::pair<std::string, std::string>> files;
    if (!opt.out_dir.empty()) {
      files.emplace_back(opt.out_dir + "/qi_kernels.h", kernel_header_text(records));
      files.emplace_back(opt.out_dir + "/qi_kernels.json", kernel_json_text(records));
    }
    if (!opt.plots_dir.empty()) {
      std::ifstream previous(opt.plots_dir + "/kernels.md");  // its measured-quality block is kept
      std::ostringstream previous_md;
      previous_md << previous.rdbuf();
      for (auto& f : kernel_doc_files(records, opt.plots_dir, previous_md.str())) files.push_back(std::move(f));
    }
    rt_resample::cli::write_files_atomically(files);
    if (!opt.out_dir.empty()) log("wrote " + opt.out_dir + "/qi_kernels.{h,json}");
    if (!opt.plots_dir.empty()) log("wrote plots and kernels.md into " + opt.plots_dir);
    std::snprintf(line, sizeof line, "total %.1f s", seconds_since(t0));
    log(line);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qi-design: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
