#include "config_tree.h"

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace rt_resample {
namespace config {

const Node* Node::find(const std::string& key) const {
  if (kind != kMap) return nullptr;
  for (const auto& m : members) {
    if (m.first == key) return &m.second;
  }
  return nullptr;
}

namespace {

[[noreturn]] void fail(int line, const std::string& what) {
  throw std::runtime_error("line " + std::to_string(line) + ": " + what);
}

// Flow-style values: JSON, or YAML flow collections with plain (unquoted) scalars.
class FlowParser {
 public:
  // depth: the nesting already around the value (a flow collection inside YAML blocks).
  FlowParser(const std::string& text, std::size_t pos, int line, bool json, int depth = 0)
      : s_(text), i_(pos), line_(line), json_(json), depth_(depth) {}

  Node value() {
    skip_space();
    // Tags such as !!opencv-matrix before the value (YAML) are dropped, in a loop: a file of
    // tags alone must not recurse either.
    while (!json_ && peek() == '!') {
      while (i_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
      skip_space();
    }
    if (i_ >= s_.size()) fail(line_, "unexpected end of input");
    const NestingGuard nesting(&depth_, line_);
    Node n;
    n.line = line_;
    const char c = s_[i_];
    if (c == '[') {
      n.kind = Node::kSequence;
      ++i_;
      skip_space();
      if (peek() == ']') { ++i_; return n; }
      for (;;) {
        n.items.push_back(value());
        skip_space();
        if (peek() == ',') { ++i_; skip_space(); if (!json_ && peek() == ']') { ++i_; return n; } continue; }
        if (peek() == ']') { ++i_; return n; }
        fail(line_, "expected ',' or ']' in a sequence");
      }
    }
    if (c == '{') {
      n.kind = Node::kMap;
      ++i_;
      skip_space();
      if (peek() == '}') { ++i_; return n; }
      for (;;) {
        skip_space();
        std::string key = json_ || peek() == '"' || peek() == '\'' ? quoted() : plain(":");
        skip_space();
        if (peek() != ':') fail(line_, "expected ':' after key '" + key + "'");
        ++i_;
        n.members.emplace_back(key, value());
        skip_space();
        if (peek() == ',') { ++i_; continue; }
        if (peek() == '}') { ++i_; return n; }
        fail(line_, "expected ',' or '}' in a mapping");
      }
    }
    if (c == '"' || c == '\'') {
      n.scalar = quoted();
      // FileStorage::BASE64 in JSON: "$base64$<header and data>".
      if (json_ && n.scalar.rfind("$base64$", 0) == 0) return decode_base64_data(n.scalar.substr(8), n.line);
      return n;
    }
    n.scalar = plain(",]}");
    if (n.scalar.empty()) fail(line_, std::string("unexpected character '") + c + "'");
    return n;
  }

  std::size_t pos() const { return i_; }
  int line() const { return line_; }
  void skip_space() {
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '\n') { ++line_; ++i_; }
      else if (std::isspace(static_cast<unsigned char>(c))) ++i_;
      else if (c == '#' && !json_) { while (i_ < s_.size() && s_[i_] != '\n') ++i_; }
      // FileStorage::writeComment in JSON writes "// text" to the end of the line.
      else if (c == '/' && json_ && i_ + 1 < s_.size() && s_[i_ + 1] == '/') {
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
      }
      else break;
    }
  }
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }

 private:
  std::string quoted() {
    const char q = peek();
    if (q != '"' && q != '\'') fail(line_, "expected a quoted string");
    ++i_;
    std::string out;
    while (i_ < s_.size() && s_[i_] != q) {
      if (s_[i_] == '\n') fail(line_, "unterminated string");
      if (s_[i_] == '\\' && q == '"' && i_ + 1 < s_.size()) {
        const char e = s_[++i_];
        out += e == 'n' ? '\n' : e == 't' ? '\t' : e;
      } else {
        out += s_[i_];
      }
      ++i_;
    }
    if (i_ >= s_.size()) fail(line_, "unterminated string");
    ++i_;
    return out;
  }
  std::string plain(const char* stops) {
    const std::size_t b = i_;
    while (i_ < s_.size() && s_[i_] != '\n' && !std::strchr(stops, s_[i_]) &&
           !(s_[i_] == '#' && !json_)) {
      ++i_;
    }
    std::size_t e = i_;
    while (e > b && std::isspace(static_cast<unsigned char>(s_[e - 1]))) --e;
    return s_.substr(b, e - b);
  }

  const std::string& s_;
  std::size_t i_;
  int line_;
  bool json_;
  int depth_;
};

struct Line {
  int number;
  int indent;
  std::string text;        // without indentation and comment
  std::size_t offset;      // of text in the document
};

std::string strip_comment(const std::string& s) {
  bool in_q = false;
  char q = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_q) { if (c == q) in_q = false; continue; }
    if (c == '"' || c == '\'') { in_q = true; q = c; continue; }
    if (c == '#' && (i == 0 || std::isspace(static_cast<unsigned char>(s[i - 1])))) return s.substr(0, i);
  }
  return s;
}

class YamlParser {
 public:
  explicit YamlParser(const std::string& text) : text_(text) {
    std::size_t pos = 0;
    int number = 1;
    while (pos <= text.size()) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string::npos) end = text.size();
      std::string raw = text.substr(pos, end - pos);
      if (!raw.empty() && raw.back() == '\r') raw.pop_back();
      if (raw.find('\t') != std::string::npos && raw.find_first_not_of(" \t") != std::string::npos &&
          raw.find_first_not_of(' ') < raw.size() && raw[raw.find_first_not_of(' ')] == '\t')
        fail(number, "tab used for indentation");
      std::string body = strip_comment(raw);
      const std::size_t first = body.find_first_not_of(' ');
      if (first != std::string::npos) {
        std::string t = body.substr(first);
        while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
        const bool directive = first == 0 && (t[0] == '%' || t == "---" || t == "...");
        if (!directive && !t.empty()) lines_.push_back({number, int(first), t, pos + first});
        if (first == 0 && t.rfind("--- ", 0) == 0) fail(number, "content after '---' is not supported");
      }
      pos = end + 1;
      ++number;
    }
  }

  Node document() {
    if (lines_.empty()) fail(1, "empty document");
    Node n = block(lines_[0].indent);
    if (k_ < lines_.size()) fail(lines_[k_].number, "unexpected indentation");
    return n;
  }

 private:
  // A block collection whose entries start at exactly `indent`.
  Node block(int indent) {
    const NestingGuard nesting(&depth_, lines_[k_].number);
    Node n;
    n.line = lines_[k_].number;
    const bool seq = lines_[k_].text[0] == '-' && (lines_[k_].text.size() == 1 || lines_[k_].text[1] == ' ');
    n.kind = seq ? Node::kSequence : Node::kMap;
    while (k_ < lines_.size() && lines_[k_].indent == indent) {
      const Line& l = lines_[k_];
      if (seq) {
        if (l.text[0] != '-') fail(l.number, "expected '- ' in a sequence");
        const std::string rest = l.text.size() > 1 ? l.text.substr(1) : "";
        const std::size_t off = l.offset + 1;
        ++k_;
        n.items.push_back(inline_or_nested(rest, off, l.number, indent));
      } else {
        const std::size_t colon = key_end(l.text);
        if (colon == std::string::npos) fail(l.number, "expected 'key: value'");
        std::string key = l.text.substr(0, colon);
        while (!key.empty() && key.back() == ' ') key.pop_back();
        if (key.size() >= 2 && (key[0] == '"' || key[0] == '\'') && key.back() == key[0])
          key = key.substr(1, key.size() - 2);
        const std::size_t off = l.offset + colon + 1;
        ++k_;
        n.members.emplace_back(key, inline_or_nested(l.text.substr(colon + 1), off, l.number, indent));
      }
    }
    if (k_ < lines_.size() && lines_[k_].indent > indent) fail(lines_[k_].number, "unexpected indentation");
    return n;
  }

  static std::size_t key_end(const std::string& t) {
    bool in_q = false;
    char q = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const char c = t[i];
      if (in_q) { if (c == q) in_q = false; continue; }
      if ((c == '"' || c == '\'') && i == 0) { in_q = true; q = c; continue; }
      if (c == ':' && (i + 1 == t.size() || t[i + 1] == ' ')) return i;
    }
    return std::string::npos;
  }

  // The value after "key:" or "-": a scalar, a flow collection (may span lines), a tag alone, or
  // nothing, in which case a more indented block follows.
  Node inline_or_nested(std::string rest, std::size_t offset, int number, int indent) {
    std::size_t b = rest.find_first_not_of(' ');
    std::string tag;
    if (b != std::string::npos && rest[b] == '!') {  // drop a tag
      const std::size_t e = rest.find(' ', b);
      tag = rest.substr(b, e == std::string::npos ? std::string::npos : e - b);
      offset += e == std::string::npos ? rest.size() : e;
      rest = e == std::string::npos ? "" : rest.substr(e);
      b = rest.find_first_not_of(' ');
    }
    if (b == std::string::npos) {
      if (k_ < lines_.size() && lines_[k_].indent > indent) return block(lines_[k_].indent);
      // "key:" followed by a sequence at the same indentation is valid YAML for maps.
      if (k_ < lines_.size() && lines_[k_].indent == indent && lines_[k_].text[0] == '-' &&
          (lines_[k_].text.size() == 1 || lines_[k_].text[1] == ' '))
        return block(indent);
      Node empty;
      empty.line = number;
      return empty;
    }
    if (rest[b] == '|' || rest[b] == '>') {
      // A block scalar: FileStorage::BASE64 writes "data: !!binary |" and indented base64 lines.
      if (tag != "!!binary")
        fail(number, "block scalars ('|', '>') are only supported for !!binary (FileStorage base64) data");
      std::string b64;
      while (k_ < lines_.size() && lines_[k_].indent > indent) b64 += lines_[k_++].text;
      return decode_base64_data(b64, number);
    }
    if (rest[b] == '[' || rest[b] == '{') {
      FlowParser p(text_, offset + b, number, false, depth_);
      Node v = p.value();
      // Skip the lines the flow collection consumed.
      const int last = p.line();
      while (k_ < lines_.size() && lines_[k_].number <= last) ++k_;
      return v;
    }
    Node s;
    s.line = number;
    std::string v = rest.substr(b);
    if (v.size() >= 2 && (v[0] == '"' || v[0] == '\'') && v.back() == v[0]) v = v.substr(1, v.size() - 2);
    s.scalar = v;
    return s;
  }

  const std::string& text_;
  std::vector<Line> lines_;
  std::size_t k_ = 0;
  int depth_ = 0;
};

}  // namespace

NestingGuard::NestingGuard(int* depth, int line) : depth_(depth) {
  if (++*depth_ > kMaxNestingDepth) {
    --*depth_;
    fail(line, "nested deeper than " + std::to_string(kMaxNestingDepth) + " levels (not a calibration file?)");
  }
}

Node decode_base64_data(const std::string& text, int line) {
  // Decode, ignoring whitespace; '=' padding may end each encoded chunk.
  std::vector<unsigned char> bytes;
  unsigned int acc = 0;
  int bits = 0;
  for (const char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else if (c == '=') { acc = 0; bits = 0; continue; }
    else if (std::isspace(c)) continue;
    else fail(line, std::string("base64 data: unexpected character '") + ch + "'");
    acc = (acc << 6) | unsigned(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<unsigned char>((acc >> bits) & 0xff));
    }
  }
  constexpr std::size_t kHeader = 24;  // OpenCV's base64 header: the element types, space padded
  if (bytes.size() < kHeader) fail(line, "base64 data: shorter than OpenCV's 24-byte header");
  const std::string header(bytes.begin(), bytes.begin() + kHeader);
  // The header: [count]type ... (u c w s i f d h), e.g. "1d" or "2i1f".
  std::vector<char> types;
  std::size_t i = 0;
  while (i < header.size() && header[i] != ' ') {
    int count = 0;
    while (i < header.size() && std::isdigit(static_cast<unsigned char>(header[i]))) {
      count = count * 10 + (header[i++] - '0');
      if (count > 4096) fail(line, "base64 data: bad header '" + header + "'");
    }
    if (count == 0) count = 1;
    if (i >= header.size() || !std::strchr("ucwsifd", header[i]) || header[i] == '\0')
      fail(line, "base64 data: header '" + header.substr(0, header.find(' ')) +
                     "' is not an OpenCV element type list (u c w s i f d)");
    for (int k = 0; k < count; ++k) types.push_back(header[i]);
    ++i;
  }
  if (types.empty()) fail(line, "base64 data: empty header");
  if (header.find_first_not_of(' ', i) != std::string::npos) fail(line, "base64 data: bad header '" + header + "'");
  auto size_of = [](char t) -> std::size_t {
    switch (t) {
      case 'u': case 'c': return 1;
      case 'w': case 's': return 2;
      case 'i': case 'f': return 4;
      default: return 8;
    }
  };
  Node out;
  out.kind = Node::kSequence;
  out.line = line;
  std::size_t pos = kHeader, k = 0;
  while (pos < bytes.size()) {
    const char t = types[k++ % types.size()];
    const std::size_t n = size_of(t);
    if (pos + n > bytes.size()) fail(line, "base64 data: truncated (the data ends inside an element)");
    std::uint64_t u = 0;
    for (std::size_t b = 0; b < n; ++b) u |= std::uint64_t(bytes[pos + b]) << (8 * b);  // little-endian
    pos += n;
    char buf[40];
    switch (t) {
      case 'u': std::snprintf(buf, sizeof buf, "%u", unsigned(u)); break;
      case 'c': std::snprintf(buf, sizeof buf, "%d", int(std::int8_t(u))); break;
      case 'w': std::snprintf(buf, sizeof buf, "%u", unsigned(u)); break;
      case 's': std::snprintf(buf, sizeof buf, "%d", int(std::int16_t(u))); break;
      case 'i': std::snprintf(buf, sizeof buf, "%d", int(std::int32_t(std::uint32_t(u)))); break;
      case 'f': {
        const std::uint32_t w = std::uint32_t(u);
        float f;
        std::memcpy(&f, &w, 4);
        std::snprintf(buf, sizeof buf, "%.9g", double(f));
        break;
      }
      default: {
        double d;
        std::memcpy(&d, &u, 8);
        std::snprintf(buf, sizeof buf, "%.17g", d);
        break;
      }
    }
    Node e;
    e.line = line;
    e.scalar = buf;
    out.items.push_back(std::move(e));
  }
  return out;
}

Node parse_yaml(const std::string& text) { return YamlParser(text).document(); }

Node parse_json(const std::string& text) {
  FlowParser p(text, 0, 1, true);
  Node n = p.value();
  p.skip_space();
  if (p.pos() < text.size()) fail(p.line(), "trailing characters after the JSON value");
  return n;
}

}  // namespace config
}  // namespace rt_resample
