// qi-design: reproduces the thesis's quasi-interpolator optimization (ch. III) and writes the
// kernels rt_resample uses, rt_resample/generated/qi_kernels.{h,json}. See docs/qi_design.md.
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "qi_design/baseline_kernels.h"
#include "qi_design/kernel_plots.h"
#include "qi_design/kernel_set.h"
#include "qi_design/optimize_quasi_interpolator.h"
#include "qi_design/write_kernel_files.h"

namespace {

const char kHelp[] =
    "usage: qi-design [options]\n"
    "\n"
    "Reproduces the thesis's quasi-interpolator optimization (ch. III): for each degree N it\n"
    "minimizes F(d) = int_0^d E(w)/w^2 dw over the symmetric generators phi in {N, N+1, R=-1, L=1}\n"
    "and a symmetric prefilter, by deterministic multi-start Nelder-Mead, and binary-searches the\n"
    "largest admissible d (overshoot <= 1.0025 in band, |phi_qi^| <= 0.025 for |w| >= 3/4 when\n"
    "N >= 2, stable prefilter). It emits the optimized kernels with the baselines and the thesis's\n"
    "published kernels in rt_resample's KernelDef format. Without --out-dir or --regenerate nothing\n"
    "is written: it prints the table (a dry run).\n"
    "\n"
    "output\n"
    "  --out-dir DIR     write qi_kernels.h and qi_kernels.json into the existing directory DIR\n"
    "  --regenerate      write them into the source tree's rt_resample/generated/ (the qi-kernels\n"
    "                    CMake target); refused with --fast or a non-default search\n"
    "  --plots DIR       also write SVG plots and kernels.md (the docs/kernels/ material) into DIR\n"
    "  --quiet           no progress lines\n"
    "search\n"
    "  --degrees LIST    comma-separated degrees to optimize, from 1..3 (default 1,2,3)\n"
    "  --no-optimize     emit only the baselines and the published kernels\n"
    "  --starts N        Nelder-Mead starts per bandwidth (default 40, at least 1)\n"
    "  --seed S          seed of the deterministic start stream (default 20150601)\n"
    "  --threads T       worker threads (default 2)\n"
    "  --d D             optimize at this fixed bandwidth in (0, 0.5] instead of the binary search\n"
    "  --bisection K     binary-search steps (default 9: d to 0.5/2^9)\n"
    "  --ifir-taps K     IFIR width, odd, 0 for none (default 5, the thesis's choice)\n"
    "  --fir-taps K      FIR width, odd (default 1: no FIR part); with --ifir-taps 0 a pure FIR\n"
    "  --continuous      require a continuous generator (regularity R = 0 instead of -1)\n"
    "  --fast            8 starts, 5 bisection steps, looser Nelder-Mead tolerances (tests)\n"
    "  -h, --help        this text\n"
    "\n"
    "Exit status: 0 success, 1 failure during the run (nothing is overwritten), 2 bad usage.\n";

struct Options {
  std::string out_dir, plots_dir;
  bool regenerate = false, optimize = true, quiet = false, fast = false, continuous = false;
  std::vector<int> degrees = {1, 2, 3};
  int starts = 40, threads = 2, bisection = 9, ifir_taps = 5, fir_taps = 1;
  unsigned long long seed = 20150601;
  double fixed_d = 0;
  bool nondefault_search = false;
};

[[noreturn]] void usage_error(const std::string& msg) {
  std::fprintf(stderr, "qi-design: %s (see --help)\n", msg.c_str());
  std::exit(2);
}

long parse_int(const std::string& opt, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || errno || x < lo || x > hi)
    usage_error(opt + " needs an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" + v + "'");
  return x;
}

bool is_dir(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(kHelp, stdout);
      std::exit(0);
    } else if (a == "--out-dir") {
      o.out_dir = value();
    } else if (a == "--plots") {
      o.plots_dir = value();
    } else if (a == "--regenerate") {
      o.regenerate = true;
    } else if (a == "--no-optimize") {
      o.optimize = false;
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--fast") {
      o.fast = true;
    } else if (a == "--continuous") {
      o.continuous = true;
      o.nondefault_search = true;
    } else if (a == "--degrees") {
      o.degrees.clear();
      std::string v = value(), item;
      for (size_t p = 0; p <= v.size(); ++p) {
        if (p == v.size() || v[p] == ',') {
          const int d = static_cast<int>(parse_int("--degrees", item, 1, 3));
          for (int e : o.degrees)
            if (e == d) usage_error("--degrees lists " + item + " twice");
          o.degrees.push_back(d);
          item.clear();
        } else {
          item += v[p];
        }
      }
      o.nondefault_search = true;
    } else if (a == "--starts") {
      o.starts = static_cast<int>(parse_int(a, value(), 1, 100000));
      o.nondefault_search = o.nondefault_search || o.starts != 40;
    } else if (a == "--seed") {
      o.seed = static_cast<unsigned long long>(parse_int(a, value(), 0, 1L << 62));
      o.nondefault_search = true;
    } else if (a == "--threads") {
      o.threads = static_cast<int>(parse_int(a, value(), 1, 256));
    } else if (a == "--bisection") {
      o.bisection = static_cast<int>(parse_int(a, value(), 0, 40));
      o.nondefault_search = true;
    } else if (a == "--ifir-taps" || a == "--fir-taps") {
      const int k = static_cast<int>(parse_int(a, value(), 0, 17));
      if (k % 2 == 0 && !(a == "--ifir-taps" && k == 0)) usage_error(a + " needs an odd width");
      (a == "--ifir-taps" ? o.ifir_taps : o.fir_taps) = k;
      o.nondefault_search = true;
    } else if (a == "--d") {
      const std::string v = value();
      char* end = nullptr;
      o.fixed_d = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(o.fixed_d > 0 && o.fixed_d <= 0.5)) usage_error("--d needs a number in (0, 0.5], got '" + v + "'");
      o.nondefault_search = true;
    } else {
      usage_error("unknown option '" + a + "'");
    }
  }
  if (o.ifir_taps == 0 && o.fir_taps == 1) usage_error("--ifir-taps 0 needs --fir-taps > 1 (a filter to optimize)");
  if (o.regenerate && !o.out_dir.empty()) usage_error("--regenerate and --out-dir exclude each other");
  if (o.regenerate && (o.fast || o.nondefault_search || !o.optimize))
    usage_error("--regenerate writes the committed files: only with the default full search");
  if (o.regenerate) o.out_dir = std::string(QI_DESIGN_SOURCE_ROOT) + "/rt_resample/generated";
  if (!o.out_dir.empty() && !is_dir(o.out_dir)) usage_error("output directory '" + o.out_dir + "' does not exist");
  if (!o.plots_dir.empty() && !is_dir(o.plots_dir)) usage_error("plot directory '" + o.plots_dir + "' does not exist");
  return o;
}

const char* degree_name(int n) { return n == 1 ? "linear" : n == 2 ? "quadratic" : "cubic"; }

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
    for (const auto& k : baseline_kernels()) records.push_back(derive_kernel_record(k, "baseline"));
    for (const auto& k : published_kernels()) records.push_back(derive_kernel_record(k, "published"));
    char line[256];
    std::snprintf(line, sizeof line, "derived %zu baseline and published kernels in %.2f s", records.size(), seconds_since(t0));
    log(line);

    if (opt.optimize)
      for (int n : opt.degrees) {
        const auto t1 = std::chrono::steady_clock::now();
        SearchOptions s;
        s.name = std::string("sacht-") + degree_name(n);
        if (opt.ifir_taps != 5 || opt.fir_taps != 1)
          s.name += "-ifir" + std::to_string(opt.ifir_taps) + "-fir" + std::to_string(opt.fir_taps);
        if (opt.continuous) s.name += "-c0";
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
        // The random starts never come near the thesis's published optimum: it is reached, not
        // used (the published cubic is truncated, so there is nothing to exclude for N = 3).
        if (n == 1) s.excluded = {sacht_published_linear()};
        if (n == 2) s.excluded = {sacht_published_quadratic()};
        QuasiInterpolator k;
        if (opt.fixed_d > 0) {
          const std::vector<LocalOptimum> r = minimize_F(s, opt.fixed_d);
          k = r.front().kernel;
        } else {
          k = design_quasi_interpolator(s).kernel;
        }
        records.push_back(derive_kernel_record(k, "optimized"));
        const KernelRecord& r = records.back();
        std::snprintf(line, sizeof line, "%s: d = %.5f, F(d) = %.9e, %s, %.1f s", s.name.c_str(), k.d, r.F,
                      r.admissibility.admissible ? "admissible" : "NOT admissible", seconds_since(t1));
        log(line);
      }

    std::printf("%-26s %2s %2s %5s %7s %13s %13s %13s %11s %4s %7s\n", "kernel", "N", "W", "order", "d",
                "F(d)", "F(0.34)", "F(0.5)", "C_asymp", "adm", "gain");
    for (const KernelRecord& r : records)
      std::printf("%-26s %2d %2d %5d %7.5f %13.6e %13.6e %13.6e %11.4e %4s %7.4f\n", r.kernel.name.c_str(),
                  r.kernel.degree, r.kernel.support, r.order, r.kernel.d, r.F, r.F_at[0].second, r.F_at[2].second,
                  r.asymptotic_constant, r.admissibility.admissible ? "yes" : "no", r.shift.gain);
    if (!opt.plots_dir.empty()) {
      write_kernel_docs(records, opt.plots_dir);
      log("wrote plots and kernels.md into " + opt.plots_dir);
    }
    if (!opt.out_dir.empty()) {
      const std::string h = kernel_header_text(records), j = kernel_json_text(records);
      write_files_atomically({{opt.out_dir + "/qi_kernels.h", h}, {opt.out_dir + "/qi_kernels.json", j}});
      log("wrote " + opt.out_dir + "/qi_kernels.{h,json}");
    }
    std::snprintf(line, sizeof line, "total %.1f s", seconds_since(t0));
    log(line);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qi-design: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
