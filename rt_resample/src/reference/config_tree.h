// A small tree of maps, sequences and scalars read from the YAML subset OpenCV's FileStorage and
// ROS camera_info write (%YAML directives, "---", block mappings by indentation, block sequences
// of scalars, flow [..] / {..} spanning lines, !!tags ignored, # comments), from JSON (with the
// "// ..." line comments FileStorage::writeComment puts there), or from OpenCV FileStorage XML.
// FileStorage base64 data (FileStorage::BASE64: YAML "!!binary |" blocks, XML type_id="binary",
// JSON "$base64$..." strings) is decoded into a sequence of number scalars.
// Private to rt_resample: the calibration reader is its only user.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace rt_resample {
namespace config {

struct Node {
  enum Kind { kScalar, kSequence, kMap } kind = kScalar;
  std::string scalar;                                 // kScalar (quotes removed)
  std::vector<Node> items;                            // kSequence
  std::vector<std::pair<std::string, Node>> members;  // kMap, in file order
  int line = 0;                                       // where it starts (1-based)

  const Node* find(const std::string& key) const;
};

// Nesting deeper than this (sequences / mappings / elements inside each other) is refused: the
// readers recurse, and calibration files nest 3 levels at most. A hostile file 50,000 levels deep
// is an error message, not a stack overflow.
constexpr int kMaxNestingDepth = 64;

// Throw std::runtime_error("line N: what") on malformed text (also beyond kMaxNestingDepth).
Node parse_yaml(const std::string& text);
Node parse_json(const std::string& text);
// OpenCV FileStorage XML (<opencv_storage> root). Text without child elements is a scalar (one
// token) or a sequence (several); elements named "_" are sequence items; type_id="binary" is
// base64. Throws "XML ..., not an OpenCV FileStorage" for other XML documents.
Node parse_xml(const std::string& text);

// OpenCV's base64 matrix data: a 24-byte header naming the element types ("1d", "3f", ...), then
// the little-endian elements. Returns a sequence of scalars (floats and doubles written with %.17g,
// so they read back exactly); throws std::runtime_error("line N: ...") on malformed data.
Node decode_base64_data(const std::string& base64, int line);

// Counts one level of nesting for as long as it lives; throws past kMaxNestingDepth.
class NestingGuard {
 public:
  NestingGuard(int* depth, int line);
  ~NestingGuard() { --*depth_; }
  NestingGuard(const NestingGuard&) = delete;
  NestingGuard& operator=(const NestingGuard&) = delete;

 private:
  int* depth_;
};

}  // namespace config
}  // namespace rt_resample
