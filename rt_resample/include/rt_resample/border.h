// How the signal is extended beyond the image, for the prefilter and the reconstruction alike.
#pragma once

namespace rt_resample {

enum class Border {
  kHalfSymmetric,   // ... c b a | a b c ... | c b a ...  (thesis (3.29); BorderSpec's default)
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
// and the reverse (false for an unknown name). parse_border also takes OpenCV's names for the same
// extensions: "reflect" (BORDER_REFLECT) = half-symmetric, "reflect101" / "reflect_101"
// (BORDER_REFLECT_101) = whole-symmetric, "replicate" (BORDER_REPLICATE) = clamp; border_name()
// keeps printing the canonical names. The tools (rt-warp, rt-camera, the GStreamer element)
// default to constant with fill 0, as OpenCV's remap / warpAffine (BORDER_CONSTANT).
const char* border_name(Border mode);
bool parse_border(const char* name, Border* mode);
// The accepted names for messages and help:
// "constant, half-symmetric (= reflect), whole-symmetric (= reflect101), clamp (= replicate)".
const char* border_names_help();

}  // namespace rt_resample
