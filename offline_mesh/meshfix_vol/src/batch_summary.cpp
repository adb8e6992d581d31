#include "batch_summary.h"

#include <algorithm>
#include <cstdio>
#include <optional>

#include "meshfix_vol/pipeline.h"  // json_text

namespace meshfix_vol {
namespace {

std::string fmt(double v, const char* f) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::optional<double> stage_time(const BatchRow& r, const std::string& stage) {
  for (const auto& [name, s] : r.stage_seconds)
    if (name == stage) return s;
  return std::nullopt;
}

// The cells of one row, in column order; nullopt: unknown.
std::vector<std::optional<std::string>> cells(const BatchRow& r, const std::vector<std::string>& stages) {
  auto count = [](const std::optional<long long>& v) -> std::optional<std::string> {
    if (!v) return std::nullopt;
    return std::to_string(*v);
  };
  std::vector<std::optional<std::string>> c = {r.file, r.verdict, r.exit, count(r.faces), count(r.pairs)};
  c.push_back(r.repairs.empty() ? std::nullopt : std::optional<std::string>(r.repairs));
  for (const std::string& s : stages) {
    const auto t = stage_time(r, s);
    c.push_back(t ? std::optional<std::string>(fmt(*t, "%.3f")) : std::nullopt);
  }
  c.push_back(count(r.tets));
  c.push_back(r.min_dihedral_deg ? std::optional<std::string>(fmt(*r.min_dihedral_deg, "%.3g")) : std::nullopt);
  c.push_back(r.kept ? std::nullopt : std::optional<std::string>(fmt(r.seconds, "%.1f")));
  c.push_back(r.kept ? "yes" : "no");
  c.push_back(r.failed_stage.empty() ? std::nullopt : std::optional<std::string>(r.failed_stage));
  c.push_back(r.reason.empty() ? std::nullopt : std::optional<std::string>(r.reason));
  return c;
}

std::vector<std::string> headers(const std::vector<std::string>& stages) {
  std::vector<std::string> h = {"file", "verdict", "exit", "faces", "intersecting_pairs", "repairs"};
  for (const std::string& s : stages) h.push_back(s + "_seconds");
  for (const char* k : {"tets", "min_dihedral_deg", "seconds", "kept", "failed_stage", "reason"}) h.push_back(k);
  return h;
}

std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\r\n") == std::string::npos) return v;
  std::string q = "\"";
  for (char ch : v) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

// Whether a column holds numbers (JSON numbers, right-aligned in the table).
bool numeric_column(const std::string& header) {
  return header == "faces" || header == "intersecting_pairs" || header == "tets" || header == "min_dihedral_deg" ||
         header == "seconds" || (header.size() > 8 && header.compare(header.size() - 8, 8, "_seconds") == 0);
}

}  // namespace

std::vector<std::string> batch_stage_columns(const std::vector<BatchRow>& rows) {
  std::vector<std::string> order = {"repair", "check", "phi", "psi", "measure", "advance", "tets", "omega"}, seen;
  for (const BatchRow& r : rows)
    for (const auto& st : r.stage_seconds)
      if (std::find(seen.begin(), seen.end(), st.first) == seen.end()) seen.push_back(st.first);
  std::vector<std::string> out;
  for (const std::string& s : order)
    if (std::find(seen.begin(), seen.end(), s) != seen.end()) out.push_back(s);
  for (const std::string& s : seen)
    if (std::find(order.begin(), order.end(), s) == order.end()) out.push_back(s);
  return out;
}

std::string batch_summary_csv(const std::vector<BatchRow>& rows) {
  const auto stages = batch_stage_columns(rows);
  std::string out;
  const auto h = headers(stages);
  for (size_t i = 0; i < h.size(); ++i) out += (i ? "," : "") + h[i];
  out += "\n";
  for (const BatchRow& r : rows) {
    const auto c = cells(r, stages);
    for (size_t i = 0; i < c.size(); ++i) out += (i ? "," : "") + csv_field(c[i].value_or(""));
    out += "\n";
  }
  return out;
}

std::string batch_summary_json(const std::vector<BatchRow>& rows, const std::string& in_dir, const std::string& out_dir) {
  const auto stages = batch_stage_columns(rows);
  const auto h = headers(stages);
  const long long ok = std::count_if(rows.begin(), rows.end(), [](const BatchRow& r) { return r.ok; });
  std::string out = "{\n  \"in_dir\": " + json_text(in_dir) + ",\n  \"out_dir\": " + json_text(out_dir) +
                    ",\n  \"files\": " + std::to_string(rows.size()) + ",\n  \"succeeded\": " + std::to_string(ok) +
                    ",\n  \"failed\": " + std::to_string(static_cast<long long>(rows.size()) - ok) + ",\n  \"rows\": [";
  for (size_t k = 0; k < rows.size(); ++k) {
    const auto c = cells(rows[k], stages);
    out += k ? ",\n    {" : "\n    {";
    for (size_t i = 0; i < c.size(); ++i) {
      out += (i ? ", " : "") + json_text(h[i]) + ": ";
      if (h[i] == "kept") out += rows[k].kept ? "true" : "false";
      else if (!c[i]) out += "null";
      else out += numeric_column(h[i]) ? *c[i] : json_text(*c[i]);
    }
    out += ", \"ok\": " + std::string(rows[k].ok ? "true" : "false") + ", \"written\": [";
    for (size_t i = 0; i < rows[k].written.size(); ++i) out += (i ? ", " : "") + json_text(rows[k].written[i]);
    out += "]}";
  }
  out += rows.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

std::string batch_summary_table(const std::vector<BatchRow>& rows, size_t reason_width) {
  const auto stages = batch_stage_columns(rows);
  // The terminal's columns: the CSV's, with short stage headers and verdict and exit together.
  std::vector<std::string> h = {"file", "faces", "pairs", "repairs"};
  for (const std::string& s : stages) h.push_back(s + " s");
  for (const char* k : {"tets", "min dih", "verdict (exit)", "reason"}) h.push_back(k);
  std::vector<std::vector<std::string>> table = {h};
  for (const BatchRow& r : rows) {
    const auto c = cells(r, stages);  // file verdict exit faces pairs repairs stages... tets dih seconds kept stage reason
    std::vector<std::string> line = {*c[0], c[3].value_or("-"), c[4].value_or("-"), c[5].value_or("-")};
    for (size_t i = 0; i < stages.size(); ++i) line.push_back(c[6 + i].value_or("-"));
    const size_t t = 6 + stages.size();
    line.push_back(c[t].value_or("-"));
    line.push_back(c[t + 1].value_or("-"));
    line.push_back(r.verdict + " (" + r.exit + ")");
    std::string why = c[t + 5].value_or("");
    for (char& ch : why)
      if (ch == '\n' || ch == '\t') ch = ' ';
    if (why.size() > reason_width) why = why.substr(0, reason_width - 3) + "...";
    line.push_back(why);
    table.push_back(line);
  }
  std::vector<size_t> width(h.size(), 0);
  for (const auto& line : table)
    for (size_t i = 0; i < line.size(); ++i) width[i] = std::max(width[i], line[i].size());
  std::string out;
  for (size_t k = 0; k < table.size(); ++k) {
    std::string line;
    for (size_t i = 0; i < table[k].size(); ++i) {
      const std::string& v = table[k][i];
      const bool right = i > 0 && i + 2 < table[k].size() && h[i] != "repairs";  // numbers
      const std::string pad(width[i] - v.size(), ' ');
      if (i + 1 == table[k].size()) line += v;  // the reason: no trailing blanks
      else line += (right ? pad + v : v + pad) + "  ";
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

}  // namespace meshfix_vol
