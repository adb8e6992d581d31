// The engine's two per-frame stages, exposed for tests, benchmarks and callers that manage their
// own planes (Resampler, in resampler.h, is the usual entry point):
//
//   1. prefilter: one channel of a frame -> a padded plane of coefficients c = q * f (FIR, then
//      the IFIR inverse as the exact banded LU of thesis §3.6), separable, border-extended into
//      the padding. float32, or fixed point (int32 work, int16 result, see FixedFormat).
//   2. gather: for each output pixel of a StaticMap, sum_{ty,tx} wy[ty] wx[tx] c(k0x+tx, k0y+ty).
//
// Every stage is a Highway kernel (dynamic dispatch, force_simd_target() selects) with a scalar
// definition of the same arithmetic in namespace reference beside it: the float kernels agree
// with it to float rounding, the fixed-point kernels bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rt_resample/border.h"
#include "rt_resample/engine/static_map.h"
#include "rt_resample/kernel_def.h"

namespace rt_resample {
namespace engine {

// One channel of a frame as the prefilter reads it: sample (x, y) is the 8-bit (bytes == 1),
// native-endian 16-bit (bytes == 2) or float32 (bytes == 4; prefilter_f32 only, 4-byte aligned)
// value at base + y * row_stride + x * step (all in bytes).
struct ChannelSource {
  const uint8_t* base = nullptr;
  std::ptrdiff_t row_stride = 0;
  std::ptrdiff_t step = 1;
  int bytes = 1;
};

// One output channel row destination: sample i at base + i * step (bytes), 8 or 16-bit.
struct ChannelDest {
  uint8_t* base = nullptr;
  std::ptrdiff_t step = 1;
  int bytes = 1;
};

// The exact LU factorization A = L U of one line's IFIR system (row i of A holds e_j at column
// extend(i + j)), for lines of n samples, in the form the recursions use:
//   forward   y_i = g_i - sum_{l=1..m} lower[i*m + l-1] * y_{i-l}
//   backward  c_i = inv_diag[i] * y_i - sum_{l=1..m} upper[i*m + l-1] * c_{i+l}
// (upper already divided by the diagonal). Away from the ends the rows equal the steady state
// (KernelDef::ifir_causal, ifir_gain): the first and last rows carry the boundary exactly.
// Also the FIR taps. Double, float and Q15 fixed-point copies.
struct LinePlan {
  LinePlan() = default;
  LinePlan(const KernelDef& kernel, int n, Border mode);

  int n = 0;
  int m = 0;  // IFIR half-length (0: no IFIR)
  Border mode = Border::kHalfSymmetric;
  std::vector<double> lower, upper, inv_diag;
  std::vector<float> lower_f, upper_f, inv_diag_f;
  std::vector<int32_t> lower_q, upper_q, inv_diag_q;  // Q15
  std::vector<double> fir;                            // 2r+1 taps; empty when the FIR is {1}
  std::vector<float> fir_f;
  std::vector<int32_t> fir_q;  // Q15

  // Worst-case gains (l1 norms) of the line operators, for the fixed-point headroom: of the
  // forward recursion after the FIR, and of the whole line filter q.
  double forward_gain = 1.0;
  double line_gain = 1.0;
  // Rows after which the backward recursion's impulse response stays below 1e-10: the streaming
  // prefilter starts each backward sweep this far below its band (from zero), so the truncated
  // sweep agrees with the exact one to that relative precision (exactly at the image's end).
  int settle_rows = 0;
  // The same for the forward recursion: a prefilter piece (prefilter_piece_row) starts its forward
  // recursion this many rows above its first row, from zero.
  int lead_rows = 0;
};

// Q formats of the fixed-point path for 8-bit input (all chosen from the kernel's gains so that
// no intermediate can overflow for any input in [0, 255]):
//   work     int32, value * 2^work_bits (the prefilter's recursions run here; Q15 coefficients,
//            products formed exactly in 32 bits by splitting the value, rounded to nearest)
//   coeff    int16, value * 2^coeff_bits, saturated (cannot trigger for 8-bit input)
//   weights  int16, Q(scale_bits) from KernelDef::weights_q (rows sum to 1 << scale_bits)
//   gather   int32: row sums in Q(coeff + scale), rounded to Q(coeff), times the vertical weight,
//            summed in Q(coeff + scale), rounded to an integer and saturated to [0, 255].
struct FixedFormat {
  int work_bits = 0;
  int coeff_bits = 0;
  int scale_bits = 14;
  double coeff_bound = 0;  // the largest |c| any 8-bit input can produce (2D)
};
FixedFormat fixed_format_for(const LinePlan& rows, const LinePlan& cols, int scale_bits);

// Scratch the prefilters need (elements of their type), for a plane layout and the column plan:
// eight transposed row bands and rings of a few hundred rows, never whole planes. lanes: the
// widest 32-bit vector the prefilter will run with (vector_lanes32() of the target in use, the
// widest of the CPU when none is forced); 0: enough for any target (64 lanes; several MB more at
// 1080p than a 4-lane NEON board needs).
std::size_t prefilter_scratch_elements(const PlaneLayout& layout, const LinePlan& cols, int lanes = 0);

// Prefilters one channel into `plane` (layout.elements() values), padding included.
void prefilter_f32(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                   const PlaneLayout& layout, float* plane, float* scratch);
// Fixed point: int32 scratch, the int16 result plane.
void prefilter_fixed(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                     const FixedFormat& q, const PlaneLayout& layout, int32_t* scratch, int16_t* plane);

// The same in pieces of rows, so that threads can share one channel (Resampler does): piece k of
// prefilter_pieces(cols) computes the plane's rows [prefilter_piece_row(cols, k),
// prefilter_piece_row(cols, k + 1)) with their left and right margins, from the rows' horizontal
// filter and a vertical forward recursion started cols.lead_rows above the piece from zero (the
// backward one already starts settle_rows below each band); after every piece,
// prefilter_finish_rows fills the rows above and below the image. The pieces depend on the
// column plan only, never on a thread count, and prefilter_f32 / prefilter_fixed are exactly
// these steps in order: the plane is the same however the pieces are shared out. Each running
// piece needs its own scratch.
int prefilter_pieces(const LinePlan& cols);
int prefilter_piece_row(const LinePlan& cols, int k);  // k = 0 .. pieces; k = pieces gives n
void prefilter_piece_f32(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                         const PlaneLayout& layout, int piece, float* plane, float* scratch);
void prefilter_piece_fixed(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                           const FixedFormat& q, const PlaneLayout& layout, int piece, int32_t* scratch,
                           int16_t* plane);
void prefilter_finish_rows(float* plane, const PlaneLayout& layout, Border mode);
void prefilter_finish_rows(int16_t* plane, const PlaneLayout& layout, Border mode);

// Per-kernel weight data for the gather: float pieces for Horner (float path) and the Q tables
// (fixed path) built from KernelDef::weights_q (from the pieces when the kernel has none).
struct GatherKernel {
  explicit GatherKernel(const KernelDef& kernel);
  int support = 0, degree = 0, scale_bits = 14;
  std::vector<float> pieces;       // W * (N+1), as KernelDef
  std::vector<int32_t> pair_q;     // [phase][ceil(W/2)] packed (w[2k] low, w[2k+1] high) int16
  std::vector<int32_t> single_q;   // [phase][W]
  int pairs() const { return (support + 1) / 2; }
};

// Lanes of a 32-bit vector on the target dispatch currently selects: the tile chunk size the
// gather kernels use (StaticMap::plan_tiles(vector_lanes32()) enables their gather-free path).
int vector_lanes32();

// Output row j of a map, for every channel: float values (float path) ...
void gather_row_f32(const float* const* planes, int channels, const StaticMap& map,
                    const GatherKernel& kernel, BorderSpec border, int row, float* const* out);
// ... or 8-bit values (fixed path).
void gather_row_fixed(const int16_t* const* planes, int channels, const StaticMap& map,
                      const GatherKernel& kernel, const FixedFormat& q, BorderSpec border,
                      int row, uint8_t* const* out);
// Output pixels [i0, i1) of row j only (out still indexed by the pixel's column): the engine walks
// the output in strips of columns so that an input window stays in cache from one row to the next
// (a rotation's row crosses hundreds of input rows).
void gather_row_f32(const float* const* planes, int channels, const StaticMap& map,
                    const GatherKernel& kernel, BorderSpec border, int row, int i0, int i1,
                    float* const* out);
void gather_row_fixed(const int16_t* const* planes, int channels, const StaticMap& map,
                      const GatherKernel& kernel, const FixedFormat& q, BorderSpec border,
                      int row, int i0, int i1, uint8_t* const* out);

// Interleaved <-> planar rows of 8-bit samples (the unpack stage before the prefilter and the
// pack stage after the gather): dst[c][i] = src[i * step + offsets[c]] (step 1..4), and
// dst[i * channels + c] = src[c][i] (channels 1..4).
void unpack_row(const uint8_t* src, int step, const int* offsets, int channels, int n, uint8_t* const* dst);
void pack_row(const uint8_t* const* src, int channels, int n, uint8_t* dst);
// The float path's last step for 8-bit frames in one pass: rows of float results rounded to 8 bits
// as convert_f32_to_u8 rounds (clamp to [0, 255], nearest, ties to even) and interleaved as
// pack_row interleaves (channels 1..4).
void pack_row_f32(const float* const* src, int channels, int n, uint8_t* dst);
// A YUYV row from the luma row (2 * pairs samples) and the U and V rows (pairs samples each):
// dst[4i .. 4i + 3] = y[2i], u[i], y[2i + 1], v[i]; the _f32 form from the float gather's rows,
// rounded as pack_row_f32 rounds. YUYV's two grids share the output row; it is written once.
void pack_yuyv_row(const uint8_t* y, const uint8_t* u, const uint8_t* v, int pairs, uint8_t* dst);
void pack_yuyv_row_f32(const float* y, const float* u, const float* v, int pairs, uint8_t* dst);

namespace reference {
void unpack_row(const uint8_t* src, int step, const int* offsets, int channels, int n, uint8_t* const* dst);
void pack_row(const uint8_t* const* src, int channels, int n, uint8_t* dst);
void pack_row_f32(const float* const* src, int channels, int n, uint8_t* dst);
void pack_yuyv_row(const uint8_t* y, const uint8_t* u, const uint8_t* v, int pairs, uint8_t* dst);
void pack_yuyv_row_f32(const float* y, const float* u, const float* v, int pairs, uint8_t* dst);

// The scalar definitions the kernels above are tested against (same signatures and results:
// fixed point exactly, including the streaming prefilter's banded backward sweeps; the float
// prefilter here is the exact whole-column solve, which the kernel matches to float rounding).
void prefilter_f32(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                   const PlaneLayout& layout, float* plane, float* scratch);
void prefilter_fixed(const ChannelSource& in, const LinePlan& rows, const LinePlan& cols,
                     const FixedFormat& q, const PlaneLayout& layout, int32_t* scratch, int16_t* plane);
void gather_row_f32(const float* const* planes, int channels, const StaticMap& map,
                    const GatherKernel& kernel, BorderSpec border, int row, float* const* out);
void gather_row_fixed(const int16_t* const* planes, int channels, const StaticMap& map,
                      const GatherKernel& kernel, const FixedFormat& q, BorderSpec border,
                      int row, uint8_t* const* out);
}  // namespace reference

}  // namespace engine
}  // namespace rt_resample
