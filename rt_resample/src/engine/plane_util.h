// Small scalar helpers shared by the engine's SIMD kernels and their scalar references.
#pragma once

#include <cstdint>
#include <cstring>

#include "rt_resample/border.h"
#include "rt_resample/engine/stages.h"

namespace rt_resample {
namespace engine {
namespace detail {

// A float32 sample (ChannelSource::bytes == 4).
inline float read_sample_f32(const ChannelSource& in, int x, int y) {
  float v;
  std::memcpy(&v, in.base + std::ptrdiff_t(y) * in.row_stride + std::ptrdiff_t(x) * in.step, 4);
  return v;
}

// An 8- or 16-bit sample.
inline uint32_t read_sample(const ChannelSource& in, int x, int y) {
  const uint8_t* p = in.base + std::ptrdiff_t(y) * in.row_stride + std::ptrdiff_t(x) * in.step;
  if (in.bytes == 1) return *p;
  uint16_t v;
  std::memcpy(&v, p, 2);
  return v;
}

// The padding rows above and below the image, whole rows (margins included) copied by the
// border rule; the rows' own margins must be filled first.
template <typename T>
void fill_padding_rows(T* plane, const PlaneLayout& l, Border mode) {
  const std::size_t row_bytes = sizeof(T) * std::size_t(l.width + 2 * l.pad);
  for (int y = -l.pad; y < 0; ++y)
    std::memcpy(plane + l.index(-l.pad, y), plane + l.index(-l.pad, int(extend_index(y, l.height, mode))), row_bytes);
  for (int y = l.height; y < l.height + l.pad; ++y)
    std::memcpy(plane + l.index(-l.pad, y), plane + l.index(-l.pad, int(extend_index(y, l.height, mode))), row_bytes);
}

// The left and right margins of the interior rows y0 <= y < y1 by the border rule (source
// columns computed once, the rule is the same for every row).
template <typename T>
void fill_padding_columns(T* plane, const PlaneLayout& l, Border mode, int y0, int y1) {
  constexpr int kMaxPad = 512;  // plane_layout_for() pads at most 256 + W + 2
  int left[kMaxPad], right[kMaxPad];
  const int pad = l.pad < kMaxPad ? l.pad : kMaxPad;
  for (int k = 0; k < pad; ++k) {
    left[k] = int(extend_index(-pad + k, l.width, mode));
    right[k] = int(extend_index(l.width + k, l.width, mode));
  }
  for (int y = y0; y < y1; ++y) {
    T* row = plane + l.index(0, y);
    for (int k = 0; k < pad; ++k) row[-pad + k] = row[left[k]];
    for (int k = 0; k < pad; ++k) row[l.width + k] = row[right[k]];
  }
}

// Fills the plane's padding from its interior by the border rule: the margins of every interior
// row, then whole padded rows.
template <typename T>
void fill_padding(T* plane, const PlaneLayout& l, Border mode) {
  fill_padding_columns(plane, l, mode, 0, l.height);
  fill_padding_rows(plane, l, mode);
}

// round(v * c / 2^15), exactly, in 32-bit arithmetic: |v| < 2^27 and |c| < 2^17 - 1 keep every
// partial product in range. The SIMD kernels compute the same expression lane by lane.
inline int32_t mul_q15(int32_t c, int32_t v) {
  const int32_t vh = v >> 14;          // floor
  const int32_t vl = v & 0x3FFF;       // v - vh * 2^14, in [0, 2^14)
  const int32_t t = vl * c + (1 << 14);
  return (vh * c + (t >> 14)) >> 1;
}

inline int16_t saturate_i16(int32_t v) {
  return int16_t(v < -32768 ? -32768 : v > 32767 ? 32767 : v);
}

inline int32_t round_shift(int32_t v, int bits) {
  return bits == 0 ? v : (v + (1 << (bits - 1))) >> bits;
}

constexpr int kMaxLanes = 64;      // the widest vector of 32-bit lanes on any Highway target
constexpr int kVerticalBand = 64;  // output rows per backward sweep of the streaming prefilter
// Rows per prefilter piece (stages.h, prefilter_pieces): 1080 rows make 2 pieces. Each piece
// repeats lead_rows of the forward recursion above it (14-30 rows for the sacht kernels), so
// more pieces cost more: see prefilter_pieces for the choice.
constexpr int kPrefilterPieceRows = 512;
constexpr int kMaxIfirHalf = 4;    // IFIR half-length m the engine supports (9 taps)

// Row rings of the streaming prefilter for vectors of n lanes.
struct RingSizes {
  int settle = 0;        // backward look-ahead rows
  int forward_rows = 0;  // ring of FIR'd + forward-filtered rows
  int fir_rows = 0;      // ring of horizontally filtered rows awaiting the vertical FIR
  std::ptrdiff_t stride(int width) const { return (std::ptrdiff_t(width) + 64 + 63) / 64 * 64; }
};
inline RingSizes ring_sizes(const LinePlan& cols, int n) {
  auto up = [n](int v) { return (v + n - 1) / n * n; };
  RingSizes r;
  r.settle = cols.settle_rows;
  r.forward_rows = up(kVerticalBand + r.settle + 5 * n + cols.m);  // bands arrive 4n rows at a time
  r.fir_rows = cols.fir.empty() ? 0 : up(int(cols.fir.size()) + 4 * n);
  return r;
}

}  // namespace detail
}  // namespace engine
}  // namespace rt_resample
