// qi-design: reproduces the thesis's quasi-interpolator optimization (ch. III) and writes the
// kernels rt_resample uses, rt_resample/generated/qi_kernels.{h,json}. See docs/qi_design.md.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "qi_design/kernel_set.h"
#include "qi_design/write_kernel_files.h"

namespace {

const char kHelp[] =
    "usage: qi-design [options]\n"
    "\n"
    "Optimizes quasi-interpolators (piecewise-polynomial generator phi + IFIR prefilter q) as in\n"
    "the thesis's chapter III and emits them with the baselines in rt_resample's KernelDef format.\n"
    "Without --out-dir or --regenerate nothing is written (a dry run that prints the table).\n"
    "\n"
    "  --out-dir DIR     write qi_kernels.h and qi_kernels.json into the existing directory DIR\n"
    "  --regenerate      write them into the source tree's rt_resample/generated/ (what the\n"
    "                    qi-kernels CMake target does); files are replaced only on success\n"
    "  --no-optimize     emit only the baselines and the published kernels\n"
    "  -h, --help        this text\n";

struct Options {
  std::string out_dir;
  bool regenerate = false;
  bool optimize = true;
};

[[noreturn]] void usage_error(const std::string& msg) {
  std::fprintf(stderr, "qi-design: %s (see --help)\n", msg.c_str());
  std::exit(2);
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
    } else if (a == "--regenerate") {
      o.regenerate = true;
    } else if (a == "--no-optimize") {
      o.optimize = false;
    } else {
      usage_error("unknown option '" + a + "'");
    }
  }
  if (o.regenerate && !o.out_dir.empty()) usage_error("--regenerate and --out-dir exclude each other");
  if (o.regenerate) o.out_dir = std::string(QI_DESIGN_SOURCE_ROOT) + "/rt_resample/generated";
  if (!o.out_dir.empty()) {
    struct stat st;
    if (stat(o.out_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      usage_error("output directory '" + o.out_dir + "' does not exist");
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace qi_design;
  const Options opt = parse(argc, argv);
  try {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<KernelRecord> records;
    for (const auto& k : baseline_kernels()) records.push_back(derive_kernel_record(k, "baseline"));
    for (const auto& k : published_kernels()) records.push_back(derive_kernel_record(k, "published"));
    const double t_derive = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "[qi-design] derived %zu baseline/published kernels in %.2f s\n", records.size(), t_derive);
    if (opt.optimize) std::fprintf(stderr, "[qi-design] optimizer: not in this build yet, emitting baselines only\n");

    std::printf("%-26s %2s %2s %5s %6s %13s %13s %13s %11s %6s %7s\n", "kernel", "N", "W", "order", "d",
                "F(d)", "F(0.34)", "F(0.5)", "C_asymp", "adm", "gain");
    for (const KernelRecord& r : records)
      std::printf("%-26s %2d %2d %5d %6.3f %13.6e %13.6e %13.6e %11.4e %6s %7.4f\n", r.kernel.name.c_str(),
                  r.kernel.degree, r.kernel.support, r.order, r.kernel.d, r.F, r.F_at[0].second, r.F_at[2].second,
                  r.asymptotic_constant, r.admissibility.admissible ? "yes" : "no", r.shift.gain);
    if (!opt.out_dir.empty()) {
      const std::string h = kernel_header_text(records), j = kernel_json_text(records);
      write_file_atomically(opt.out_dir + "/qi_kernels.h", h);
      write_file_atomically(opt.out_dir + "/qi_kernels.json", j);
      std::fprintf(stderr, "[qi-design] wrote %s/qi_kernels.{h,json}\n", opt.out_dir.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qi-design: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
