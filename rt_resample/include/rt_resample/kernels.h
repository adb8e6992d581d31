// The kernels of rt_resample/generated/qi_kernels.h by name, and the evaluation of a KernelDef's
// generator phi: point values, tap weights at a position, and the antiderivative (for box-integrated
// reconstruction, i.e. antialiased downscaling).
//
// Conventions (kernel_def.h): phi has support [-W/2, W/2) made of W unit pieces on half-open
// intervals, so at a piece boundary the value of the piece on the right is used.
#pragma once

#include <string>
#include <string_view>

#include "rt_resample/kernel_def.h"

namespace rt_resample {

// Every kernel of the generated header, in its order. count is 0 when the header is absent from
// this build.
struct KernelList {
  const KernelDef* data = nullptr;
  int count = 0;
  const KernelDef* begin() const { return data; }
  const KernelDef* end() const { return data + count; }
};
KernelList all_kernels();

// The kernel whose JSON name is `name`, or nullptr.
const KernelDef* find_kernel(std::string_view name);

// The kernel rt-warp and the benches use when none is named: "sacht-quadratic" (optimized) when
// present, else "sacht-published-quadratic", else the first kernel of the header; nullptr when there is none.
const KernelDef* default_kernel();

// "name1, name2, ..." for error messages.
std::string kernel_names();

// Empty when `kernel` is internally consistent (sizes, non-null arrays, odd symmetric filter lengths,
// finite numbers, a non-singular IFIR); otherwise what is wrong.
std::string validate_kernel(const KernelDef& kernel);

// phi(x).
double kernel_value(const KernelDef& kernel, double x);

// The W tap weights at position x: the sample k0 + t gets weight w[t] (w has kernel.support
// entries); returns k0 = floor(x - W/2) + 1.
long kernel_weights(const KernelDef& kernel, double x, double* w);

// Phi(x) = integral of phi from -W/2 to x (0 below the support, the integral of phi above it).
double kernel_integral(const KernelDef& kernel, double x);

// Tap weights of the reconstruction averaged over the box [x - width/2, x + width/2]:
// w[t] = (Phi(x + width/2 - k) - Phi(x - width/2 - k)) / width for k = k0 + t, t < count, with
// count = box_tap_count(kernel, width). width must be > 0. Returns k0.
long kernel_box_weights(const KernelDef& kernel, double x, double width, double* w);
int box_tap_count(const KernelDef& kernel, double width);

}  // namespace rt_resample
