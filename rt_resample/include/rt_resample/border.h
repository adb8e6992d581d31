// How the signal is extended beyond the image, for the prefilter and the reconstruction alike.
#pragma once

namespace rt_resample {

enum class Border {
  kHalfSymmetric,   // ... c b a | a b c ... | c b a ...  (thesis (3.29); the default)
  kWholeSymmetric,  // ... c b | a b c ... | b a ...      (mirror about the edge sample)
  kClamp,           // ... a a | a b c ... | c c ...
  kConstant,        // outside the image the output is `fill` (the inside extends half-symmetric)
};

struct BorderSpec {
  Border mode = Border::kHalfSymmetric;
  double fill = 0.0;  // used by kConstant
};

// The in-image sample index that index i (any integer) stands for in a signal of n >= 1 samples
// extended by `mode` (kConstant answers as kHalfSymmetric: the inside extends that way).
// Periodic forms, so any i works: half-symmetric has period 2n, whole-symmetric 2n - 2.
long extend_index(long i, long n, Border mode);

// The mode's name as the CLI spells it ("half-symmetric", "whole-symmetric", "clamp", "constant"),
// and the reverse (false for an unknown name).
const char* border_name(Border mode);
bool parse_border(const char* name, Border* mode);

}  // namespace rt_resample
