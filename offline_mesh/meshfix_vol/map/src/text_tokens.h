// Whitespace tokenizer over a whole text file, shared by the mesh readers of this library.
// Keeps the line of every token so that errors can name it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace meshfix_vol_map::detail {

class TextTokens {
 public:
  // Splits `text` at whitespace; when `comment` is non-zero, the rest of a line after it is skipped.
  TextTokens(const std::string& text, char comment);

  bool done() const { return pos_ >= tokens_.size(); }
  // Tokens left; counts read from a file are checked against it before anything is allocated.
  long long remaining() const { return static_cast<long long>(tokens_.size() - std::min(pos_, tokens_.size())); }
  const std::string& peek() const;
  int line() const;  // line of the next token (or of the last one at the end)
  std::string next();
  // Line of the last token taken (0 before the first).
  int last_line() const { return pos_ == 0 ? 0 : lines_[std::min(pos_, lines_.size()) - 1]; }
  // Skips the tokens left on line `ln` (line-oriented formats: OFF's colours after a vertex or face).
  void skip_line(int ln) {
    while (!done() && lines_[pos_] == ln) ++pos_;
  }
  // Numeric reads; on failure set `error` ("<what> expected at line L, got 'x'") and return false.
  bool next_double(double& v, std::string& error, const char* what);
  bool next_int(long long& v, std::string& error, const char* what);

 private:
  // The next token for a numeric read and its line, or null (error set) at the end of the file.
  const std::string* take_number(std::string& error, const char* what, int& ln);

  std::vector<std::string> tokens_;
  std::vector<int> lines_;
  size_t pos_ = 0;
};

// False, with `error` = "N <what>, more than the limit of L (--max-elements)", when a count read
// from a file (or reached while reading one) is above the element limit of meshfix-check /
// meshfix-vol --check. `what`: e.g. "vertices declared", "triangles or more".
bool within_limit(long long n, long long limit, const char* what, std::string& error);
// The element limit as the readers apply it: max_elements clamped to 1..2^31-1 (indices are int).
inline long long element_limit(long long max_elements) {
  return std::clamp(max_elements, 1LL, 2147483647LL);
}

// Reads a whole file; false when it cannot be opened.
bool read_file(const std::string& path, std::string& text);

// `s` with every byte that is not part of a well-formed UTF-8 sequence (stray continuation
// bytes, overlong forms, surrogates, code points above U+10FFFF, truncated sequences) replaced
// by U+FFFD, so that text copied from a bad file into JSON stays valid JSON.
std::string to_valid_utf8(const std::string& s);

// Lower-cased extension without the dot ("" when none).
std::string extension_of(const std::string& path);

}  // namespace meshfix_vol_map::detail
