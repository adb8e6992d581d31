// fuzz_cli: rt_resample::cli::Parser (the command-line grammar every tool shares) with a row of
// every kind (flags bound and called, texts bound and called, int and long long integers,
// numbers with closed / open / unbounded ranges, an optional-value option, aliases, sections, a
// positional and a repeated positional), and the strict number readers on each argument.
// Input: the arguments, separated by NUL bytes (argv[0] is the tool's name).
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "rt_resample/cli.h"

namespace cli = rt_resample::cli;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> args{"fuzz-tool"};
  std::string cur;
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += char(data[i]);
    }
  }
  if (!cur.empty() || size == 0) args.push_back(cur);
  if (args.size() > 64)
    return 0;  // argv is short; long ones add nothing the parser treats differently
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());

  bool quiet = false, json = false;
  int calls = 0, frames = 10;
  long long seed = 0;
  double alpha = 0.5, scale = 1, offset = 0;
  std::string out = "out.png", mode;
  std::optional<std::string> opt_value;
  bool opt_seen = false;
  std::vector<std::string> inputs;
  std::string first;
  cli::Parser p("fuzz-tool", "fuzz-tool [options] FIRST [INPUT...]\nfuzz-tool --help",
                "Every kind of row.");
  p.section("Flags");
  p.flag("-q,--quiet", "say less", &quiet);
  p.flag("--json", "JSON lines", [&] { json = true; });
  p.section("Values");
  p.text("-o,--output", "FILE", "output file", &out);
  p.text(
      "--mode", "NAME", "a mode (fast or exact)",
      [&](const std::string& v) {
        if (v != "fast" && v != "exact")
          throw std::invalid_argument("wants fast or exact, got '" + v + "'");
        mode = v;
      },
      "fast");
  p.integer("--frames", "N", "frames", &frames, 1, 100000);
  p.integer("--seed", "S", "seed", &seed, -(1LL << 40), 1LL << 40);
  p.number("--alpha", "A", "alpha", &alpha, cli::Range::closed(0, 1));
  p.number("--scale", "S", "scale", &scale, cli::Range::above(0));
  p.number("--offset", "D", "offset", &offset);
  cli::Option o;
  o.names = {"--level", "-l"};
  o.arg = cli::Option::Arg::kOptional;
  o.value_name = "L";
  o.help = "optional level\nsecond line";
  o.default_text = "auto";
  o.set = [&](const std::optional<std::string>& v) {
    opt_seen = true;
    opt_value = v;
    if (v) (void)cli::parse_integer(*v, 0, 9);
  };
  p.add(o);
  p.positional("FIRST", "the first input", [&](const std::string& v) { first = v; });
  p.positional(
      "INPUT", "more inputs", [&](const std::string& v) { inputs.push_back(v); }, true);
  p.epilog("Exit status: 0, 1 or 2.");

  const std::optional<int> rc = p.parse(int(argv.size()), argv.data());
  if (rc) {
    FUZZ_CHECK(*rc == 0 || *rc == 2);
  } else {
    // Parsed: every value is one the rows accept.
    FUZZ_CHECK(frames >= 1 && frames <= 100000);
    FUZZ_CHECK(seed >= -(1LL << 40) && seed <= (1LL << 40));
    FUZZ_CHECK(alpha >= 0 && alpha <= 1);
    FUZZ_CHECK(scale > 0 && std::isfinite(scale));
    FUZZ_CHECK(std::isfinite(offset));
    FUZZ_CHECK(mode.empty() || mode == "fast" || mode == "exact");
  }
  (void)quiet, (void)json, (void)calls;
  // The strict readers and the list splitter on every argument.
  for (const auto& a : args) {
    try {
      const double v = cli::parse_number(a, cli::Range::above(-1));
      FUZZ_CHECK(std::isfinite(v) && v > -1);
    } catch (const std::invalid_argument&) {
    }
    try {
      const long long v = cli::parse_integer(a, -5, 1LL << 50);
      FUZZ_CHECK(v >= -5 && v <= (1LL << 50));
    } catch (const std::invalid_argument&) {
    }
    for (const auto& item : cli::split_list(a))
      FUZZ_CHECK(!item.empty() && item.find(',') == std::string::npos);
  }
  return 0;
}
