// The command-line grammar every qiwarp tool shares (rt-warp, rt-camera, rt-bench, rt-quality,
// qi-design, meshfix-vol, meshfix-check, meshfix-vol-apps), and the strict number parsing that
// platform's warp settings (rt-camera's options, the GStreamer element's properties) use too.
//
// Rules, the same in every tool:
//   --opt value and --opt=value both; a flag refuses "=value"; "--" ends the options; "-" and
//   negative numbers ("-1.5") are positional arguments; an option's value may start with '-';
//   numbers are the whole text, finite and within the option's range ("1e-4abc", "2.7" for an
//   integer, "nan" are refused); a usage error prints "TOOL: MESSAGE (see --help)" naming the
//   option and exits 2 before any file is opened; --help prints the help generated from the same
//   rows that parse; --version prints version_line(TOOL).
//
//   rt_resample::cli::Parser p("rt-bench", "rt-bench [options]", "Speed of the engine.");
//   p.integer("--frames", "N", "frames per measurement", &frames, 1, 100000);
//   p.flag("--json", "one JSON object per case", &json);
//   if (auto rc = p.parse(argc, argv)) return *rc;   // 0 after --help/--version, 2 after an error
#pragma once

#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rt_resample::cli {

// ---- Strict numbers ------------------------------------------------------------------------

// A range of accepted values; open ends exclude the bound. The default accepts every finite number.
struct Range {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  bool lo_open = false, hi_open = false;
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range at_least(double lo) { return {lo, HUGE_VAL, false, false}; }
  static Range above(double lo) { return {lo, HUGE_VAL, true, false}; }
  bool contains(double v) const;
};

// "in 1..256", "in (0, 0.5]", ">= 0", "> 0" or "" (any finite value).
std::string range_text(const Range& r);

// The whole text as one finite number in `r` (no leading blanks, no trailing characters).
// Throws std::invalid_argument("wants a number in 0..1, got '1e-4abc'").
double parse_number(const std::string& text, const Range& r = {});
// The whole text as a decimal integer in lo..hi (no fraction, no exponent).
// Throws std::invalid_argument("wants an integer in 1..256, got '2.7'").
long long parse_integer(const std::string& text, long long lo, long long hi);

// The shortest text of `v` as the help shows defaults (printf %g).
std::string number_text(double v);

// Splits "a,b,c" at commas (empty items dropped).
std::vector<std::string> split_list(const std::string& text);

// ---- Version -------------------------------------------------------------------------------

// CMake's PROJECT_VERSION, e.g. "0.1.0".
const char* project_version();
// "TOOL 0.1.0 (Highway targets: AVX3 AVX2 SSE4 SSSE3 EMU128)": the targets compiled in, best first.
std::string version_line(const std::string& tool);

// ---- The option table and its parser -------------------------------------------------------

// One row: the names ("--frames", or "-q,--quiet": the first long name is the canonical one the
// messages use), what follows it, the help line, the default shown in brackets, and what to do.
struct Option {
  enum class Arg { kNone, kRequired, kOptional };
  std::vector<std::string> names;
  Arg arg = Arg::kNone;
  std::string value_name;   // help: "N", "FILE", "WxH"
  std::string help;         // words, wrapped; "\n" starts a new line
  std::string default_text; // "" : none shown
  // kNone: called with ""; kRequired: with the value; kOptional: with the value or nullopt.
  // A std::invalid_argument thrown here becomes the usage error "NAME: what()".
  std::function<void(const std::optional<std::string>&)> set;
};

class Parser {
 public:
  // `synopsis`: the usage lines after "usage: " (several lines: "\n" between them); `about`: a
  // paragraph printed before the options.
  Parser(std::string tool, std::string synopsis, std::string about = "");

  // Help groups: a title line before the rows that follow.
  Parser& section(const std::string& title);
  Parser& add(Option o);
  // A flag: sets *target = true (or calls `on`).
  Parser& flag(const std::string& names, const std::string& help, bool* target);
  Parser& flag(const std::string& names, const std::string& help, std::function<void()> on);
  // A text value; the default shown is *target unless `default_text` is given.
  Parser& text(const std::string& names, const std::string& value_name, const std::string& help,
               std::string* target);
  Parser& text(const std::string& names, const std::string& value_name, const std::string& help,
               std::function<void(const std::string&)> on, const std::string& default_text = "");
  // Strict integers and finite numbers; the default shown is the target's value before parsing.
  Parser& integer(const std::string& names, const std::string& value_name, const std::string& help, int* target,
                  long long lo, long long hi);
  Parser& integer(const std::string& names, const std::string& value_name, const std::string& help,
                  long long* target, long long lo, long long hi);
  Parser& number(const std::string& names, const std::string& value_name, const std::string& help, double* target,
                 const Range& range = {});
  // Positional arguments, in order: each call takes one (`repeat`: every further one).
  Parser& positional(const std::string& value_name, const std::string& help,
                     std::function<void(const std::string&)> on, bool repeat = false);
  // Text after the options (exit status, notes).
  Parser& epilog(const std::string& text);

  std::string help() const;
  // Parses argv[1..argc-1]. --help / --version print to stdout and give 0; a usage error prints
  // "TOOL: MESSAGE (see --help)" to stderr and gives 2; nullopt: parsed, go on.
  std::optional<int> parse(int argc, const char* const* argv) const;
  // The usage-error form for checks after parse(): prints it and returns 2.
  int usage_error(const std::string& message) const;
  const std::string& tool() const { return tool_; }

 private:
  struct Positional {
    std::string value_name, help;
    std::function<void(const std::string&)> on;
    bool repeat;
  };
  struct Row {
    bool is_section;
    std::string title;  // a section
    Option option;
  };
  const Option* find(const std::string& name) const;
  void parse_or_throw(int argc, const char* const* argv, bool* done) const;

  std::string tool_, synopsis_, about_, epilog_;
  std::vector<Row> rows_;
  std::vector<Positional> positionals_;
};

// Thrown by Parser for a usage error (the message without the tool's prefix).
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

}  // namespace rt_resample::cli
