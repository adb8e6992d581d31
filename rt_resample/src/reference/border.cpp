#include <cstring>

#include "rt_resample/border.h"

namespace rt_resample {

long extend_index(long i, long n, Border mode) {
  if (i >= 0 && i < n) return i;
  switch (mode) {
    case Border::kClamp:
      return i < 0 ? 0 : n - 1;
    case Border::kWholeSymmetric: {
      if (n == 1) return 0;
      const long period = 2 * n - 2;
      long r = i % period;
      if (r < 0) r += period;
      return r < n ? r : period - r;
    }
    case Border::kHalfSymmetric:
    case Border::kConstant:
    default: {
      const long period = 2 * n;
      long r = i % period;
      if (r < 0) r += period;
      return r < n ? r : period - 1 - r;
    }
  }
}

const char* border_name(Border mode) {
  switch (mode) {
    case Border::kHalfSymmetric: return "half-symmetric";
    case Border::kWholeSymmetric: return "whole-symmetric";
    case Border::kClamp: return "clamp";
    case Border::kConstant: return "constant";
  }
  return "?";
}

bool parse_border(const char* name, Border* mode) {
  static const Border all[] = {Border::kHalfSymmetric, Border::kWholeSymmetric, Border::kClamp,
                               Border::kConstant};
  for (Border b : all) {
    if (!std::strcmp(name, border_name(b))) {
      *mode = b;
      return true;
    }
  }
  // OpenCV's names for the same extensions (cv::BORDER_REFLECT, BORDER_REFLECT_101, BORDER_REPLICATE).
  static const struct {
    const char* name;
    Border mode;
  } aliases[] = {{"reflect", Border::kHalfSymmetric},
                 {"reflect101", Border::kWholeSymmetric},
                 {"reflect_101", Border::kWholeSymmetric},
                 {"replicate", Border::kClamp}};
  for (const auto& a : aliases) {
    if (!std::strcmp(name, a.name)) {
      *mode = a.mode;
      return true;
    }
  }
  return false;
}

const char* border_names_help() {
  return "constant, half-symmetric (= reflect), whole-symmetric (= reflect101), clamp (= replicate)";
}

}  // namespace rt_resample
