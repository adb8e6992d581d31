// OpenCV FileStorage XML into the config tree (see config_tree.h). A small, strict reader of what
// FileStorage writes: <?xml ...?>, <!-- comments -->, the <opencv_storage> root, elements with
// attributes (type_id), text of whitespace-separated tokens (double-quoted strings may hold
// spaces), the five predefined entities and numeric character references. No DTDs, CDATA or
// processing instructions inside the document.
#include <cctype>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "config_tree.h"

namespace rt_resample {
namespace config {
namespace {

[[noreturn]] void fail(int line, const std::string& what) {
  throw std::runtime_error("line " + std::to_string(line) + ": " + what);
}

bool name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ':';
}

class XmlParser {
 public:
  explicit XmlParser(const std::string& s) : s_(s) {}

  Node document() {
    if (s_.compare(0, 3, "\xEF\xBB\xBF") == 0) i_ = 3;  // UTF-8 byte order mark
    skip_misc();
    if (s_.compare(i_, 5, "<?xml") == 0) {
      const std::size_t e = s_.find("?>", i_);
      if (e == std::string::npos) fail(line_, "unterminated <?xml ...?> declaration");
      advance_to(e + 2);
    }
    skip_misc();
    if (s_.compare(i_, 2, "<!") == 0)
      fail(line_, "XML with a DOCTYPE or CDATA section: not an OpenCV FileStorage (it writes neither)");
    if (peek() != '<') fail(line_, "XML: expected the root element");
    const int root_line = line_;
    std::string name;
    std::vector<std::pair<std::string, std::string>> attrs;
    bool empty = false;
    open_tag(&name, &attrs, &empty);
    if (name != "opencv_storage")
      throw std::runtime_error("line " + std::to_string(root_line) + ": XML document with root element <" + name +
                               ">, not an OpenCV FileStorage (its root is <opencv_storage>)");
    Node root;
    root.kind = Node::kMap;
    root.line = root_line;
    if (!empty) root = content(name, root_line);
    if (root.kind != Node::kMap) fail(root_line, "<opencv_storage> must hold named elements");
    skip_misc();
    if (i_ < s_.size()) fail(line_, "content after </opencv_storage>");
    return root;
  }

 private:
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void advance_to(std::size_t e) {
    for (; i_ < e && i_ < s_.size(); ++i_)
      if (s_[i_] == '\n') ++line_;
  }
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) advance_to(i_ + 1);
  }
  // Whitespace and comments.
  void skip_misc() {
    for (;;) {
      skip_space();
      if (s_.compare(i_, 4, "<!--") != 0) return;
      const std::size_t e = s_.find("-->", i_ + 4);
      if (e == std::string::npos) fail(line_, "unterminated comment");
      advance_to(e + 3);
    }
  }

  std::string name() {
    const std::size_t b = i_;
    while (i_ < s_.size() && name_char(s_[i_])) ++i_;
    if (i_ == b) fail(line_, "XML: expected an element name");
    return s_.substr(b, i_ - b);
  }

  // After '<': name, attributes, '>' or '/>'.
  void open_tag(std::string* n, std::vector<std::pair<std::string, std::string>>* attrs, bool* empty) {
    ++i_;  // '<'
    *n = name();
    attrs->clear();
    for (;;) {
      skip_space();
      if (i_ >= s_.size()) fail(line_, "XML: <" + *n + " is not closed (truncated file?)");
      if (peek() == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '>') {
        i_ += 2;
        *empty = true;
        return;
      }
      if (peek() == '>') {
        ++i_;
        *empty = false;
        return;
      }
      const std::string a = name();
      skip_space();
      if (peek() != '=') fail(line_, "XML: expected '=' after attribute " + a + " of <" + *n + ">");
      ++i_;
      skip_space();
      const char q = peek();
      if (q != '"' && q != '\'') fail(line_, "XML: attribute " + a + " of <" + *n + "> needs a quoted value");
      const std::size_t e = s_.find(q, i_ + 1);
      if (e == std::string::npos) fail(line_, "XML: unterminated attribute value");
      const std::string v = unescape(s_.substr(i_ + 1, e - i_ - 1));
      advance_to(e + 1);
      attrs->emplace_back(a, v);
    }
  }

  std::string unescape(const std::string& t) const {
    std::string out;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] != '&') {
        out += t[k];
        continue;
      }
      const std::size_t e = t.find(';', k);
      if (e == std::string::npos) fail(line_, "XML: '&' without ';'");
      const std::string ent = t.substr(k + 1, e - k - 1);
      if (ent == "lt") out += '<';
      else if (ent == "gt") out += '>';
      else if (ent == "amp") out += '&';
      else if (ent == "quot") out += '"';
      else if (ent == "apos") out += '\'';
      else if (ent.size() > 1 && ent[0] == '#') {
        const long c = ent[1] == 'x' ? std::strtol(ent.c_str() + 2, nullptr, 16) : std::strtol(ent.c_str() + 1, nullptr, 10);
        if (c <= 0 || c > 127) fail(line_, "XML: character reference &" + ent + "; outside ASCII");
        out += char(c);
      } else {
        fail(line_, "XML: unknown entity &" + ent + ";");
      }
      k = e;
    }
    return out;
  }

  // Splits text into tokens: whitespace-separated, or "quoted strings".
  void tokens(const std::string& raw, int line, std::vector<Node>* out) const {
    const std::string t = unescape(raw);
    std::size_t k = 0;
    while (k < t.size()) {
      if (std::isspace(static_cast<unsigned char>(t[k]))) {
        if (t[k] == '\n') ++line;
        ++k;
        continue;
      }
      Node n;
      n.line = line;
      if (t[k] == '"') {
        const std::size_t e = t.find('"', k + 1);
        if (e == std::string::npos) fail(line, "XML: unterminated quoted string");
        n.scalar = t.substr(k + 1, e - k - 1);
        k = e + 1;
      } else {
        const std::size_t b = k;
        while (k < t.size() && !std::isspace(static_cast<unsigned char>(t[k]))) ++k;
        n.scalar = t.substr(b, k - b);
      }
      out->push_back(std::move(n));
    }
  }

  // The content of element `tag` up to and including its end tag.
  Node content(const std::string& tag, int start_line) {
    const NestingGuard nesting(&depth_, start_line);
    std::vector<Node> text_items;                     // tokens of the element's own text
    std::vector<std::pair<std::string, Node>> kids;   // child elements in order
    std::vector<Node> seq_items;                      // text tokens and "_" children, in order
    bool has_text = false;
    for (;;) {
      if (i_ >= s_.size()) fail(start_line, "XML: <" + tag + "> is not closed (truncated file?)");
      if (s_.compare(i_, 4, "<!--") == 0) {
        const std::size_t e = s_.find("-->", i_ + 4);
        if (e == std::string::npos) fail(line_, "unterminated comment");
        advance_to(e + 3);
        continue;
      }
      if (s_.compare(i_, 2, "</") == 0) {
        const int l = line_;
        i_ += 2;
        const std::string n = name();
        skip_space();
        if (peek() != '>') fail(line_, "XML: expected '>' in </" + n + ">");
        ++i_;
        if (n != tag) fail(l, "XML: </" + n + "> closes <" + tag + "> (opened at line " + std::to_string(start_line) + ")");
        break;
      }
      if (peek() == '<') {
        if (s_.compare(i_, 2, "<!") == 0 || s_.compare(i_, 2, "<?") == 0)
          fail(line_, "XML: CDATA, DOCTYPE or processing instructions are not part of FileStorage XML");
        const int l = line_;
        std::string n;
        std::vector<std::pair<std::string, std::string>> attrs;
        bool empty = false;
        open_tag(&n, &attrs, &empty);
        Node child;
        child.line = l;
        if (!empty) child = content(n, l);
        child.line = l;
        for (const auto& a : attrs) {
          if (a.first != "type_id") continue;
          if (a.second == "binary") {
            if (child.kind != Node::kScalar && child.kind != Node::kSequence)
              fail(l, "XML: <" + n + " type_id=\"binary\"> must hold base64 text");
            std::string b64;
            if (child.kind == Node::kScalar) b64 = child.scalar;
            for (const Node& it : child.items) b64 += it.scalar;
            child = decode_base64_data(b64, l);
          } else if (child.kind == Node::kScalar && child.scalar.empty()) {
            child.kind = Node::kMap;  // an empty typed structure
          }
        }
        seq_items.push_back(child);
        kids.emplace_back(n, std::move(child));
        continue;
      }
      const std::size_t e = s_.find('<', i_);
      const std::size_t end = e == std::string::npos ? s_.size() : e;
      const int l = line_;
      const std::string raw = s_.substr(i_, end - i_);
      advance_to(end);
      std::vector<Node> t;
      tokens(raw, l, &t);
      if (!t.empty()) has_text = true;
      for (Node& n : t) {
        text_items.push_back(n);
        seq_items.push_back(std::move(n));
      }
    }
    Node out;
    out.line = start_line;
    if (kids.empty()) {
      if (text_items.size() == 1) {
        out.scalar = text_items[0].scalar;
      } else if (text_items.size() > 1) {
        out.kind = Node::kSequence;
        out.items = std::move(text_items);
      }
      return out;
    }
    bool all_items = true;
    for (const auto& k : kids) all_items = all_items && k.first == "_";
    if (all_items) {
      out.kind = Node::kSequence;
      out.items = std::move(seq_items);
      return out;
    }
    if (has_text) fail(start_line, "XML: <" + tag + "> mixes text and named elements");
    out.kind = Node::kMap;
    for (auto& k : kids) {
      if (k.first == "_") fail(k.second.line, "XML: unnamed element <_> inside the mapping <" + tag + ">");
      out.members.emplace_back(k.first, std::move(k.second));
    }
    return out;
  }

  const std::string& s_;
  std::size_t i_ = 0;
  int line_ = 1;
  int depth_ = 0;
};

}  // namespace

Node parse_xml(const std::string& text) { return XmlParser(text).document(); }

}  // namespace config
}  // namespace rt_resample
