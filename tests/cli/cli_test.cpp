// The shared command-line grammar (rt_resample/cli.h): strict numbers, --opt=value and --opt value,
// flags, positionals, "--", optional values, generated help, --version; the OpenCV border names
// and the pixel-format names every front end accepts.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rt_resample/border.h"
#include "rt_resample/cli.h"
#include "rt_resample/engine/pixel_format.h"

namespace cli = rt_resample::cli;

namespace {

std::string number_error(const std::string& text, const cli::Range& r = {}) {
  try {
    cli::parse_number(text, r);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string integer_error(const std::string& text, long long lo, long long hi) {
  try {
    cli::parse_integer(text, lo, hi);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Runs `p` on `args` (argv[0] added) and returns its result (-1: go on).
int run(const cli::Parser& p, std::vector<std::string> args) {
  args.insert(args.begin(), "tool");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  const auto rc = p.parse(int(argv.size()), argv.data());
  return rc ? *rc : -1;
}

}  // namespace

TEST_CASE("numbers: the whole text, finite, within the range") {
  CHECK(cli::parse_number("1e-4") == doctest::Approx(1e-4));
  CHECK(cli::parse_number("-2.5", cli::Range::closed(-3, 3)) == -2.5);
  CHECK(number_error("1e-4abc") == "wants a finite number, got '1e-4abc'");
  CHECK(number_error("nan") == "wants a finite number, got 'nan'");
  CHECK(number_error("inf") != "");
  CHECK(number_error("") != "");
  CHECK(number_error(" 1") != "");
  CHECK(number_error("1e999") != "");
  CHECK(number_error("0.7", {0, 0.5, true, false}) == "wants a number in (0, 0.5], got '0.7'");
  CHECK(number_error("0", cli::Range::above(0)) == "wants a number > 0, got '0'");
  CHECK(number_error("-1", cli::Range::at_least(0)) == "wants a number >= 0, got '-1'");
  CHECK(number_error("nan", cli::Range::closed(-1, 1)) == "wants a number in -1..1, got 'nan'");
  CHECK(number_error("0.5", {0, 0.5, true, false}) == "");
}

TEST_CASE("integers: decimal digits only, within lo..hi") {
  CHECK(cli::parse_integer("42", 1, 100) == 42);
  CHECK(cli::parse_integer("-3", -5, 5) == -3);
  CHECK(cli::parse_integer("4611686018427387904", 0, 1LL << 62) == (1LL << 62));
  CHECK(integer_error("2.7", 1, 256) == "wants an integer in 1..256, got '2.7'");
  for (const char* bad : {"1e3", "2.0", "nan", "", " 4", "4 ", "0x10", "257", "0", "99999999999999999999"})
    CHECK(integer_error(bad, 1, 256) != "");
}

TEST_CASE("lists: split at commas") {
  CHECK(cli::split_list("a,b,,c") == std::vector<std::string>{"a", "b", "c"});
  CHECK(cli::split_list("").empty());
}

TEST_CASE("parser: --opt=value and --opt value, flags, positionals, errors exit 2") {
  int n = 5;
  double x = 0.5;
  bool f = false;
  std::string s = "def";
  std::vector<std::string> pos;
  std::string optional = "unset";
  cli::Parser p("tool", "tool [options] FILE...");
  p.integer("--count,-n", "N", "how many", &n, 1, 10)
      .number("--x", "X", "a ratio", &x, cli::Range::closed(0, 1))
      .flag("-f,--flag", "a flag", &f)
      .text("--name", "S", "a name", &s)
      .add({{"--opt"}, cli::Option::Arg::kOptional, "V", "optional value", "",
            [&](const std::optional<std::string>& v) { optional = v ? *v : "none"; }})
      .positional("FILE", "files", [&](const std::string& v) { pos.push_back(v); }, true);

  CHECK(run(p, {"--count=3", "--x", "0.25", "-f", "--name=a=b", "in", "-", "out"}) == -1);
  CHECK(n == 3);
  CHECK(x == 0.25);
  CHECK(f);
  CHECK(s == "a=b");  // only the first '=' splits
  CHECK(pos == std::vector<std::string>{"in", "-", "out"});
  CHECK(run(p, {"-2.5", "-.5"}) == -1);  // negative numbers are positional
  CHECK(pos.back() == "-.5");
  CHECK(run(p, {"-n", "7", "--", "--count"}) == -1);
  CHECK(n == 7);
  CHECK(pos.back() == "--count");  // after "--" everything is positional
  CHECK(run(p, {"--name", "-x"}) == -1);  // a required value may start with '-'
  CHECK(s == "-x");
  CHECK(run(p, {"--opt"}) == -1);
  CHECK(optional == "none");
  CHECK(run(p, {"--opt", "v1"}) == -1);
  CHECK(optional == "v1");
  CHECK(run(p, {"--opt=v2", "--flag"}) == -1);
  CHECK(optional == "v2");

  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--count=2.7"}, {"--count", "2.7"}, {"--x=1e-4abc"}, {"--x", "nan"},
        {"--flag=1"}, {"--bogus"}, {"--count"}, {"--count="}})
    CHECK(run(p, bad) == 2);
  n = 4;
  CHECK(run(p, {"--count=11"}) == 2);
  CHECK(n == 4);  // a refused value changes nothing

  cli::Parser one("one", "one FILE");
  one.positional("FILE", "", [](const std::string&) {});
  CHECK(run(one, {"a"}) == -1);
  CHECK(run(one, {"a", "b"}) == 2);  // unexpected argument
  CHECK(run(one, {"--help"}) == 0);
  CHECK(run(one, {"--version"}) == 0);
}

TEST_CASE("parser: the help comes from the rows that parse") {
  int n = 5;
  bool f = false;
  cli::Parser p("tool", "tool [options]", "About the tool.");
  p.section("group").integer("--count", "N", "how many", &n, 1, 10).flag("-q,--quiet", "no output", &f).epilog("Bye.");
  const std::string h = p.help();
  CHECK(h.rfind("usage: tool [options]\n", 0) == 0);
  CHECK(h.find("About the tool.") != std::string::npos);
  CHECK(h.find("group\n") != std::string::npos);
  CHECK(h.find("  --count N") != std::string::npos);
  CHECK(h.find("how many [5]") != std::string::npos);
  CHECK(h.find("  -q, --quiet") != std::string::npos);
  CHECK(h.find("--version") != std::string::npos);
  CHECK(h.find("Bye.") != std::string::npos);
  for (std::size_t a = 0, b; (b = h.find('\n', a)) != std::string::npos; a = b + 1) CHECK(b - a <= 100);
}

TEST_CASE("--version: the project version and the Highway targets compiled in") {
  const std::string v = cli::version_line("rt-x");
  CHECK(v.rfind(std::string("rt-x ") + cli::project_version() + " (Highway targets: ", 0) == 0);
  CHECK(v.back() == ')');
  CHECK(std::string(cli::project_version()).find('.') != std::string::npos);
}

TEST_CASE("borders: OpenCV's names are aliases, the canonical names print") {
  using rt_resample::Border;
  Border b;
  const struct {
    const char* name;
    Border mode;
  } names[] = {{"constant", Border::kConstant},       {"half-symmetric", Border::kHalfSymmetric},
               {"reflect", Border::kHalfSymmetric},   {"whole-symmetric", Border::kWholeSymmetric},
               {"reflect101", Border::kWholeSymmetric}, {"reflect_101", Border::kWholeSymmetric},
               {"clamp", Border::kClamp},             {"replicate", Border::kClamp}};
  for (const auto& n : names) {
    CAPTURE(n.name);
    REQUIRE(rt_resample::parse_border(n.name, &b));
    CHECK(b == n.mode);
  }
  CHECK(std::string(rt_resample::border_name(Border::kHalfSymmetric)) == "half-symmetric");
  CHECK(std::string(rt_resample::border_name(Border::kClamp)) == "clamp");
  CHECK_FALSE(rt_resample::parse_border("wrap", &b));  // OpenCV's BORDER_WRAP: not offered
  CHECK_FALSE(rt_resample::parse_border("mirror", &b));
}

TEST_CASE("engine pixel formats: gray8 and grey both") {
  using rt_resample::engine::PixelFormat;
  PixelFormat f;
  for (const char* n : {"gray8", "grey", "gray", "grey8", "GRAY8"}) {
    CAPTURE(n);
    REQUIRE(rt_resample::engine::parse_pixel_format(n, &f));
    CHECK(f == PixelFormat::kGray8);
  }
  CHECK(std::string(rt_resample::engine::pixel_format_name(PixelFormat::kGray8)) == "gray8");
}
