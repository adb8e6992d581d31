#include "text_tokens.h"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace meshfix_vol_map::detail {

TextTokens::TextTokens(const std::string& text, char comment) {
  int line = 1;
  size_t i = 0;
  const size_t n = text.size();
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (comment && c == comment) {
      while (i < n && text[i] != '\n') ++i;
    } else {
      size_t j = i;
      while (j < n && !std::isspace(static_cast<unsigned char>(text[j])) &&
             !(comment && text[j] == comment))
        ++j;
      tokens_.emplace_back(text, i, j - i);
      lines_.push_back(line);
      i = j;
    }
  }
}

const std::string& TextTokens::peek() const {
  static const std::string kEmpty;
  return done() ? kEmpty : tokens_[pos_];
}

int TextTokens::line() const {
  if (tokens_.empty()) return 1;
  return lines_[pos_ < lines_.size() ? pos_ : lines_.size() - 1];
}

std::string TextTokens::next() { return done() ? std::string() : tokens_[pos_++]; }

const std::string* TextTokens::take_number(std::string& error, const char* what, int& ln) {
  if (done()) {
    error = std::string(what) + " expected at line " + std::to_string(line()) + ", got end of file";
    return nullptr;
  }
  ln = line();
  return &tokens_[pos_++];
}

namespace {
bool not_a_number(std::string& error, const char* what, int ln, const std::string& t) {
  error = std::string(what) + " expected at line " + std::to_string(ln) + ", got '" + t + "'";
  return false;
}
}  // namespace

bool TextTokens::next_double(double& v, std::string& error, const char* what) {
  int ln = 0;
  const std::string* t = take_number(error, what, ln);
  if (!t) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(t->c_str(), &end);  // glibc strtod rounds correctly: 17 digits round-trip exactly
  // The whole token: "1\0x" (a NUL inside a token) is not 1.
  if (end == t->c_str() || end != t->c_str() + t->size()) return not_a_number(error, what, ln, *t);
  return true;
}

bool TextTokens::next_int(long long& v, std::string& error, const char* what) {
  int ln = 0;
  const std::string* t = take_number(error, what, ln);
  if (!t) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtoll(t->c_str(), &end, 10);
  if (end == t->c_str() || end != t->c_str() + t->size() || errno == ERANGE)
    return not_a_number(error, what, ln, *t);
  return true;
}

bool within_limit(long long n, long long limit, const char* what, std::string& error) {
  if (n <= limit) return true;
  error = std::to_string(n) + " " + what + ", more than the limit of " + std::to_string(limit) +
          " (--max-elements)";
  return false;
}

bool read_file(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return true;
}

std::string to_valid_utf8(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  const size_t n = s.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c < 0x80) len = 1;
    else if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) len = 3, lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    else if (c >= 0xF0 && c <= 0xF4) len = 4, lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    bool ok = len > 0 && i + len <= n;
    for (size_t k = 1; ok && k < len; ++k) {
      const unsigned char d = static_cast<unsigned char>(s[i + k]);
      ok = k == 1 ? (d >= lo && d <= hi) : (d >= 0x80 && d <= 0xBF);
    }
    if (ok) {
      o.append(s, i, len);
      i += len;
    } else {
      o += "\xEF\xBF\xBD";
      ++i;
    }
  }
  return o;
}

std::string extension_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

}  // namespace meshfix_vol_map::detail
