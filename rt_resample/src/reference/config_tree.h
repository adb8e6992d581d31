// A small tree of maps, sequences and scalars read from the YAML subset OpenCV's FileStorage and
// ROS camera_info write (%YAML directives, "---", block mappings by indentation, block sequences
// of scalars, flow [..] / {..} spanning lines, !!tags ignored, # comments) or from JSON.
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

// Both throw std::runtime_error("line N: what") on malformed text.
Node parse_yaml(const std::string& text);
Node parse_json(const std::string& text);

}  // namespace config
}  // namespace rt_resample
