// The scalar double-precision reference path: what every fast path is tested against.
// (Declarations fixed here so the real-time engine can be written against them; implemented in
// rt_resample/src/reference/.)
#pragma once

#include "rt_resample/border.h"
#include "rt_resample/coord_map.h"
#include "rt_resample/image.h"
#include "rt_resample/kernel_def.h"

#include <cstddef>
#include <vector>

namespace rt_resample {
namespace reference {

// Replaces samples by the coefficients c = q * f of the kernel (FIR, then IFIR^-1), separably,
// exactly for the border mode (kConstant prefilters half-symmetrically). O(pixels).
void prefilter(ImageView<double> image, const KernelDef& kernel, BorderSpec border);

// out(i, j, ch) = sum_k coeffs_k(ch) phi(map.x - k_x) phi(map.y - k_y), the tensor-product
// reconstruction at every map position, coefficients extended beyond the image by `border`.
// out must be map.width x map.height with coeffs' channel count.
void resample(ImageView<const double> coeffs, const CoordMap& map, const KernelDef& kernel,
              BorderSpec border, ImageView<double> out);

// As resample, but averages the reconstruction over the axis-aligned box of box_x by box_y input
// pixels centred at each map position (exactly, through phi's antiderivative): the antialiased
// reconstruction for downscaling. A box size <= 0 samples that axis at the point instead.
// kConstant: a position outside the image gives `fill`, as in resample.
void resample_box(ImageView<const double> coeffs, const CoordMap& map, double box_x, double box_y,
                  const KernelDef& kernel, BorderSpec border, ImageView<double> out);

// The whole pipeline on a copy: prefilter(image), then resample (or resample_box when a box size is
// > 0) at every map position. Returns a map.width x map.height image with image's channels.
Image<double> warp(ImageView<const double> image, const CoordMap& map, const KernelDef& kernel,
                   BorderSpec border, double box_x = 0, double box_y = 0);

// image <- taps * image along x, then along y (taps: n_taps symmetric, centred, n_taps odd), the
// signal extended by `border` (kConstant as half-symmetric). Applying the kernel's ifir this way to
// prefilter()'s output gives back its fir applied this way to the input.
void convolve_separable(ImageView<double> image, const double* taps, int n_taps, BorderSpec border);

// The exact banded LU of one line's IFIR system (ifir * c = g, c extended by `mode`), in the
// thesis's §3.6 form: exact first rows, then the steady state (KernelDef's ifir_causal/ifir_gain
// when present, else the rows' own limit), then exact last rows. solve() is O(n * m).
class IfirLineSolver {
 public:
  IfirLineSolver(const KernelDef& kernel, int n, Border mode);
  // Replaces g (n samples, stride in elements) by c.
  void solve(double* g, std::ptrdiff_t stride) const;
  // The same for `lanes` lines at once: line k's sample i is g[i * stride + k * lane_stride].
  void solve_lines(double* g, std::ptrdiff_t stride, std::ptrdiff_t lane_stride, int lanes) const;
  int exact_head_rows() const { return head_; }  // rows computed before the steady state
  int length() const { return n_; }
  // The factors A = L U of the line's banded system (border folded into the end rows), for fast
  // paths that apply them in their own arithmetic: lower()[i*m + l-1] = L(i, i-l) (unit
  // diagonal), upper()[i*(m+1) + l] = U(i, i+l), m = ifir_taps / 2.
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }

 private:
  int n_ = 0, m_ = 0, head_ = 0;
  std::vector<double> lower_;  // n * m: lower_[i*m + l-1] = L(i, i-l)
  std::vector<double> upper_;  // n * (m+1): upper_[i*(m+1) + l] = U(i, i+l)
};

}  // namespace reference
}  // namespace rt_resample
