#include "batch_row.h"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

// rt_resample's JSON reader (private to rt_resample, exported by it): the one JSON parser in the
// project; the reports are written by report_json() and need nothing more.
#include "config_tree.h"

namespace meshfix_vol {
namespace {

using rt_resample::config::Node;

std::optional<double> number(const Node* n) {
  if (!n || n->kind != Node::kScalar || n->scalar.empty() || n->scalar == "null") return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(n->scalar.c_str(), &end);
  if (end == n->scalar.c_str() || *end) return std::nullopt;
  return v;
}

std::string text(const Node* n) {
  return n && n->kind == Node::kScalar && n->scalar != "null" ? n->scalar : "";
}

bool stage_ok(const Node& report, const std::string& name) {
  const Node* stages = report.find("stages");
  if (!stages || stages->kind != Node::kSequence) return false;
  for (const Node& s : stages->items)
    if (text(s.find("name")) == name) return text(s.find("outcome")) == "ok";
  return false;
}

// "weld 12, holes 1, folds 2 (max move 0.31 mean edges)": the steps that changed something (--repair's report: a list of steps, or
// an object holding one as "steps").
std::string repairs_text(const Node& report) {
  const Node* r = report.find("repair");
  if (!r || (r->kind == Node::kScalar)) return "";
  const Node* steps = r->kind == Node::kMap ? r->find("steps") : r;
  if (!steps || steps->kind != Node::kSequence) return "";
  std::string out;
  for (const Node& s : steps->items) {
    const auto count = number(s.find("count"));
    if (!count || *count == 0) continue;
    out += (out.empty() ? "" : ", ") + text(s.find("name")) + " " + std::to_string(static_cast<long long>(*count));
    const auto moved = number(s.find("max_displacement_mean_edges"));
    if (moved && *moved > 0) {
      char b[48];
      std::snprintf(b, sizeof b, " (max move %.2g mean edges)", *moved);
      out += b;
    }
  }
  return out.empty() ? "none" : out;
}

}  // namespace

void read_batch_report(const std::string& json, BatchRow& row) {
  Node report;
  try {
    report = rt_resample::config::parse_json(json);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("not a JSON report (") + e.what() + ")");
  }
  if (report.kind != Node::kMap || !report.find("status"))
    throw std::runtime_error("not a meshfix-vol report (no \"status\")");
  row.verdict = text(report.find("status"));
  row.ok = row.verdict == "valid" || row.verdict == "written";
  row.failed_stage = text(report.find("failed_stage"));
  auto count = [&](const char* key) -> std::optional<long long> {
    const auto v = number(report.find(key));
    if (!v) return std::nullopt;
    return static_cast<long long>(*v);
  };
  if (row.verdict != "unreadable") row.faces = count("faces");
  if (stage_ok(report, "check")) row.pairs = count("intersecting_pairs");
  if (stage_ok(report, "tets")) row.tets = count("tets");
  row.min_dihedral_deg = number(report.find("min_dihedral_deg"));
  row.repairs = repairs_text(report);
  row.stage_seconds.clear();
  if (const Node* st = report.find("stage_seconds"); st && st->kind == Node::kMap)
    for (const auto& [name, v] : st->members)
      if (const auto s = number(&v)) row.stage_seconds.emplace_back(name, *s);
  row.written.clear();
  if (const Node* w = report.find("written"); w && w->kind == Node::kSequence)
    for (const Node& f : w->items) row.written.push_back(text(&f));
  row.reason = text(report.find("message"));
  const Node* omega = report.find("omega");
  if (!row.ok && omega && omega->kind == Node::kMap) {
    // Where Ω stopped and why, first: the message repeats Ω's reason after a generic prefix.
    char head[160];
    const auto reached = number(omega->find("s_reached"));
    std::snprintf(head, sizeof head, "omega stopped at s=%.3g (%s path, %lld steps, %lld refinements): ",
                  reached ? *reached : 0.0, text(omega->find("path")).empty() ? "no" : text(omega->find("path")).c_str(),
                  static_cast<long long>(number(omega->find("steps")).value_or(0)),
                  static_cast<long long>(number(omega->find("refinements")).value_or(0)));
    row.reason = head + text(omega->find("reason"));
  }
}

}  // namespace meshfix_vol
