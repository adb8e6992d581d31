#include "rt_resample/cli.h"

#include <hwy/highway.h>
#include <hwy/targets.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#ifndef QIWARP_PROJECT_VERSION
#error "QIWARP_PROJECT_VERSION: set by rt_resample/src/cli/sources.cmake from PROJECT_VERSION"
#endif

namespace rt_resample::cli {

// ---- Strict numbers ------------------------------------------------------------------------

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string range_text(const Range& r) {
  const bool lo = std::isfinite(r.lo), hi = std::isfinite(r.hi);
  if (lo && hi) {
    if (!r.lo_open && !r.hi_open) return "in " + number_text(r.lo) + ".." + number_text(r.hi);
    return std::string("in ") + (r.lo_open ? "(" : "[") + number_text(r.lo) + ", " + number_text(r.hi) +
           (r.hi_open ? ")" : "]");
  }
  if (lo) return (r.lo_open ? "> " : ">= ") + number_text(r.lo);
  if (hi) return (r.hi_open ? "< " : "<= ") + number_text(r.hi);
  return "";
}

namespace {
std::string wants(const char* what, const std::string& range, const std::string& text) {
  return std::string("wants ") + what + (range.empty() ? "" : " ") + range + ", got '" + text + "'";
}
bool starts_blank(const std::string& t) { return !t.empty() && std::isspace(static_cast<unsigned char>(t[0])); }
}  // namespace

double parse_number(const std::string& text, const Range& r) {
  const std::string range = range_text(r);
  const char* what = std::isfinite(r.lo) || std::isfinite(r.hi) ? "a number" : "a finite number";
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || starts_blank(text) || *end != '\0' || errno == ERANGE || !r.contains(v))
    throw std::invalid_argument(wants(what, range, text));
  return v;
}

long long parse_integer(const std::string& text, long long lo, long long hi) {
  const std::string range = "in " + std::to_string(lo) + ".." + std::to_string(hi);
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || starts_blank(text) || *end != '\0' || errno == ERANGE || v < lo || v > hi)
    throw std::invalid_argument(wants("an integer", range, text));
  return v;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// ---- Version -------------------------------------------------------------------------------

const char* project_version() { return QIWARP_PROJECT_VERSION; }

std::string version_line(const std::string& tool) {
  std::string targets;
  // Highway's bits grow as targets get worse: lowest bit first is best first.
  for (int64_t rest = HWY_TARGETS; rest != 0; rest &= rest - 1)
    targets += std::string(targets.empty() ? "" : " ") + hwy::TargetName(rest & -rest);
  return tool + " " + project_version() + " (Highway targets: " + targets + ")";
}

// ---- The option table and its parser -------------------------------------------------------

namespace {
std::vector<std::string> split_names(const std::string& names) {
  std::vector<std::string> out;
  for (std::string n : split_list(names)) {
    while (!n.empty() && n.front() == ' ') n.erase(n.begin());
    out.push_back(n);
  }
  return out;
}

// The name messages use: the first long one.
const std::string& canonical(const Option& o) {
  for (const std::string& n : o.names)
    if (n.rfind("--", 0) == 0) return n;
  return o.names.front();
}

// Appends `words` wrapped to `width` columns, continuation lines indented by `indent`; "\n"
// starts a new line.
void wrap(std::string& out, std::string line, const std::string& words, std::size_t indent, std::size_t width) {
  std::istringstream paragraphs(words);
  bool first_paragraph = true;
  for (std::string paragraph; std::getline(paragraphs, paragraph); first_paragraph = false) {
    if (!first_paragraph) {
      out += line + "\n";
      line.assign(indent, ' ');
    }
    std::istringstream in(paragraph);
    bool first = true;
    for (std::string w; in >> w; first = false) {
      if (!first && line.size() + 1 + w.size() > width) {
        out += line + "\n";
        line.assign(indent, ' ');
        first = true;
      }
      line += (first ? "" : " ") + w;
    }
  }
  out += line + "\n";
}
}  // namespace

Parser::Parser(std::string tool, std::string synopsis, std::string about)
    : tool_(std::move(tool)), synopsis_(std::move(synopsis)), about_(std::move(about)) {}

Parser& Parser::section(const std::string& title) {
  rows_.push_back({true, title, {}});
  return *this;
}

Parser& Parser::add(Option o) {
  rows_.push_back({false, "", std::move(o)});
  return *this;
}

Parser& Parser::flag(const std::string& names, const std::string& help, bool* target) {
  return flag(names, help, [target] { *target = true; });
}

Parser& Parser::flag(const std::string& names, const std::string& help, std::function<void()> on) {
  return add({split_names(names), Option::Arg::kNone, "", help, "",
              [on](const std::optional<std::string>&) { on(); }});
}

Parser& Parser::text(const std::string& names, const std::string& value_name, const std::string& help,
                     std::string* target) {
  return text(names, value_name, help, [target](const std::string& v) { *target = v; }, *target);
}

Parser& Parser::text(const std::string& names, const std::string& value_name, const std::string& help,
                     std::function<void(const std::string&)> on, const std::string& default_text) {
  return add({split_names(names), Option::Arg::kRequired, value_name, help, default_text,
              [on](const std::optional<std::string>& v) { on(*v); }});
}

Parser& Parser::integer(const std::string& names, const std::string& value_name, const std::string& help,
                        int* target, long long lo, long long hi) {
  return text(names, value_name, help, [=](const std::string& v) { *target = int(parse_integer(v, lo, hi)); },
              std::to_string(*target));
}

Parser& Parser::integer(const std::string& names, const std::string& value_name, const std::string& help,
                        long long* target, long long lo, long long hi) {
  return text(names, value_name, help, [=](const std::string& v) { *target = parse_integer(v, lo, hi); },
              std::to_string(*target));
}

Parser& Parser::number(const std::string& names, const std::string& value_name, const std::string& help,
                       double* target, const Range& range) {
  return text(names, value_name, help, [=](const std::string& v) { *target = parse_number(v, range); },
              number_text(*target));
}

Parser& Parser::positional(const std::string& value_name, const std::string& help,
                           std::function<void(const std::string&)> on, bool repeat) {
  positionals_.push_back({value_name, help, std::move(on), repeat});
  return *this;
}

Parser& Parser::epilog(const std::string& text) {
  epilog_ = text;
  return *this;
}

std::string Parser::help() const {
  constexpr std::size_t kWidth = 100, kMaxIndent = 28;
  // "-q, --quiet", "--calib FILE": the short names and the canonical long name; further long
  // names (aliases) are named in the help text.
  auto lhs = [](const Option& o) {
    std::string s = " ";
    bool first = true;
    for (const std::string& n : o.names) {
      if (n.rfind("--", 0) == 0 && n != canonical(o)) continue;
      s += (first ? " " : ", ") + n;
      first = false;
    }
    if (o.arg == Option::Arg::kRequired) s += " " + o.value_name;
    if (o.arg == Option::Arg::kOptional) s += " [" + o.value_name + "]";
    return s;
  };
  auto aliases = [](const Option& o) {
    std::string s;
    for (const std::string& n : o.names)
      if (n.rfind("--", 0) == 0 && n != canonical(o)) s += (s.empty() ? " (also " : ", ") + n;
    return s.empty() ? s : s + ")";
  };
  std::vector<Option> all;
  for (const Row& r : rows_)
    if (!r.is_section) all.push_back(r.option);
  std::size_t indent = 0;
  for (const Option& o : all) indent = std::max(indent, lhs(o).size() + 2);
  for (const Positional& p : positionals_) indent = std::max(indent, p.value_name.size() + 4);
  indent = std::min(std::max<std::size_t>(indent, 16), kMaxIndent);

  std::string out;
  const std::string pad = "usage: ";
  std::istringstream syn(synopsis_);
  bool first = true;
  for (std::string l; std::getline(syn, l); first = false) out += (first ? pad : std::string(pad.size(), ' ')) + l + "\n";
  if (!about_.empty()) out += "\n" + about_ + (about_.back() == '\n' ? "" : "\n");
  out += "\n";
  auto row = [&](std::string left, const std::string& text) {
    if (left.size() + 1 > indent) {
      out += left + "\n";
      left.clear();
    }
    left.resize(indent, ' ');
    wrap(out, left, text, indent, kWidth);
  };
  for (const Positional& p : positionals_)
    if (!p.help.empty()) row("  " + p.value_name, p.help);
  for (const Row& r : rows_) {
    if (r.is_section) {
      if (out.size() < 2 || out.compare(out.size() - 2, 2, "\n\n") != 0) out += "\n";
      out += r.title + "\n";
      continue;
    }
    const Option& o = r.option;
    row(lhs(o), o.help + aliases(o) + (o.default_text.empty() ? "" : " [" + o.default_text + "]"));
  }
  row("  -h, --help", "this text");
  row("  --version", "the version and the Highway targets compiled in");
  if (!epilog_.empty()) out += "\n" + epilog_ + (epilog_.back() == '\n' ? "" : "\n");
  return out;
}

const Option* Parser::find(const std::string& name) const {
  for (const Row& r : rows_)
    if (!r.is_section)
      for (const std::string& n : r.option.names)
        if (n == name) return &r.option;
  return nullptr;
}

void Parser::parse_or_throw(int argc, const char* const* argv, bool* done) const {
  std::size_t next_positional = 0;
  bool options_end = false;
  auto take_positional = [&](const std::string& a) {
    if (next_positional >= positionals_.size()) throw UsageError("unexpected argument '" + a + "'");
    const Positional& p = positionals_[next_positional];
    if (!p.repeat) ++next_positional;
    try {
      p.on(a);
    } catch (const UsageError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      throw UsageError(p.value_name + ": " + e.what());
    }
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    // "-", and "-1.5" or "-.5" (a negative number), are positional arguments.
    const bool negative_number =
        a.size() >= 2 && a[0] == '-' && (std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.');
    if (options_end || a.size() < 2 || a[0] != '-' || negative_number) {
      take_positional(a);
      continue;
    }
    if (a == "--") {
      options_end = true;
      continue;
    }
    if (a == "-h" || a == "--help") {
      std::fputs(help().c_str(), stdout);
      *done = true;
      return;
    }
    if (a == "--version") {
      std::printf("%s\n", version_line(tool_).c_str());
      *done = true;
      return;
    }
    std::string name = a;
    std::optional<std::string> value;
    if (a.rfind("--", 0) == 0) {
      if (const std::size_t eq = a.find('='); eq != std::string::npos) {
        name = a.substr(0, eq);
        value = a.substr(eq + 1);
      }
    }
    const Option* o = find(name);
    if (!o) throw UsageError("unknown option '" + name + "'");
    const std::string& cname = canonical(*o);
    switch (o->arg) {
      case Option::Arg::kNone:
        if (value) throw UsageError(cname + " takes no value, got '" + a + "'");
        break;
      case Option::Arg::kRequired:
        if (!value) {
          if (i + 1 >= argc) throw UsageError(cname + " needs a value (" + o->value_name + ")");
          value = argv[++i];
        }
        break;
      case Option::Arg::kOptional:
        if (!value && i + 1 < argc && argv[i + 1][0] != '-') value = argv[++i];
        break;
    }
    try {
      o->set(value);
    } catch (const UsageError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      throw UsageError(cname + ": " + e.what());
    }
  }
}

std::optional<int> Parser::parse(int argc, const char* const* argv) const {
  bool done = false;
  try {
    parse_or_throw(argc, argv, &done);
  } catch (const UsageError& e) {
    return usage_error(e.what());
  }
  if (done) return 0;
  return std::nullopt;
}

int Parser::usage_error(const std::string& message) const {
  std::fprintf(stderr, "%s: %s (see --help)\n", tool_.c_str(), message.c_str());
  return 2;
}

}  // namespace rt_resample::cli
