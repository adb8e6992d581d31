// The compact, precomputed form of a CoordMap for live use: a camera's map does not change between
// frames, so the per-pixel work that does not depend on the image is done once here.
//
// Per output pixel (6 bytes; OpenCV's CV_16SC2 + CV_16UC1 maps take 6 too):
//   offset  int32   element offset, in a padded coefficient plane, of the pixel's first tap
//                   (k0x, k0y) (kernel_def.h's tap convention)
//   phase   uint16  the sub-pixel phases, x in the low byte, y in the high byte, in 1/256 pixel
//                   (kPhases = 256, the count KernelDef's fixed-point weights use)
// Pixels whose taps leave the plane's padding (or, for Border::kConstant, whose position lies
// outside the image) are *exceptions*, computed separately with the border rule: their offset
// field holds the first tap (k0x, k0y) reduced by the border rule's period, packed as two int16,
// and runs of them are listed (8 bytes per run; a row has a few). bytes() states the total.
//
// Phases are rounded to the nearest 1/256 pixel, but the first tap always comes from the exact
// position (the phase is clamped to 255/256 rather than carried into the next tap, so phi is never
// evaluated across a piece boundary: discontinuous kernels jump there). The cost of that rounding (PSNR of the
// quantized against the exact-phase reconstruction) is measured by the engine tests and stated in
// docs/engine.md. quantized_positions() returns the positions actually sampled, so a reference
// evaluated there is what the engine must reproduce exactly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rt_resample/border.h"
#include "rt_resample/coord_map.h"

namespace rt_resample {
namespace engine {

// A padded plane of prefilter coefficients: sample (x, y), -pad <= x < width + pad and
// -pad <= y < height + pad, lives at element (y + pad) * stride + (x + pad).
struct PlaneLayout {
  int width = 0;
  int height = 0;
  int pad = 0;
  std::ptrdiff_t stride = 0;
  std::size_t elements() const { return std::size_t(stride) * std::size_t(height + 2 * pad); }
  std::ptrdiff_t index(int x, int y) const { return std::ptrdiff_t(y + pad) * stride + (x + pad); }
};

// The layout the engine uses for an input grid of width x height and a kernel of `support` taps:
// padding wide enough for every tap of a position within 8 pixels of the image, or (given the map)
// of every position the map reaches, up to a quarter of the image size and 256 pixels (a 7 degree
// rotation reaches ~120 pixels out: all its pixels then take the vector path); a stride that lets
// vector loops run past the last column.
PlaneLayout plane_layout_for(int width, int height, int support, const CoordMap* map = nullptr);

class StaticMap {
 public:
  static constexpr int kPhaseBits = 8;
  static constexpr int kPhases = 1 << kPhaseBits;

  // A run of consecutive exception pixels of one output row.
  struct Exception {
    int32_t pixel;    // first output pixel index j * width + i
    int16_t count;    // pixels in the run
    int16_t outside;  // 1: Border::kConstant and the positions lie outside the image (output fill)
  };
  // The first tap of an exception pixel (from its offset field).
  static int first_tap_x(int32_t packed) { return int16_t(uint32_t(packed) & 0xFFFF); }
  static int first_tap_y(int32_t packed) { return int16_t(uint32_t(packed) >> 16); }

  StaticMap() = default;
  // map: output pixel -> input position on `layout`'s grid (at most 16000 x 16000); support: the
  // kernel's W. Throws std::invalid_argument for a non-finite or absurdly large (|v| > 1e8)
  // coordinate, naming the output pixel.
  StaticMap(const CoordMap& map, int support, const PlaneLayout& layout, BorderSpec border);

  int width() const { return width_; }
  int height() const { return height_; }
  int support() const { return support_; }
  const PlaneLayout& layout() const { return layout_; }
  const int32_t* offsets() const { return offsets_.data(); }
  const uint16_t* phases() const { return phases_.data(); }
  // Sorted by pixel. The vector loops clamp every offset to [0, max_offset()] so an exception's
  // packed taps read a harmless in-plane position; the exception pass overwrites the result.
  const std::vector<Exception>& exceptions() const { return exceptions_; }
  int32_t max_offset() const { return max_offset_; }
  bool is_exception(std::size_t pixel) const;

  // First exception index of output row j (row_first(height()) == exceptions().size()).
  std::size_t row_first(int j) const { return row_first_[std::size_t(j)]; }

  // Gather-free tiles. A row is cut into chunks of `lanes` output pixels (one vector); a chunk
  // whose first taps lie in a window of fewer than 2 * lanes - W + 1 columns and at most
  // kMaxTileRows rows (and that has no exception) is a tile: the engine loads each of its W +
  // rows - 1 input rows once as two vectors and picks every pixel's taps by in-register table
  // lookups instead of per-tap gathers. Undistortion and rotation maps are locally near-affine,
  // so almost every chunk is a tile. Per chunk: the window's first element (int32) and its row
  // count (uint8, 0 = not a tile: the gather path). plan_tiles() (re)computes them.
  static constexpr int kMaxTileRows = 8;
  void plan_tiles(int lanes);
  int tile_lanes() const { return tile_lanes_; }
  int chunks_per_row() const { return tile_lanes_ ? (width_ + tile_lanes_ - 1) / tile_lanes_ : 0; }
  const int32_t* tile_base() const { return tile_base_.data(); }
  const uint8_t* tile_rows() const { return tile_rows_.data(); }
  double tile_fraction() const;  // chunks that are tiles

  // Memory this map holds, in bytes, and per output pixel.
  std::size_t bytes() const;
  double bytes_per_pixel() const;

  // The input positions the engine actually samples (quantized to 1/256 pixel).
  CoordMap quantized_positions() const;

 private:
  int width_ = 0, height_ = 0, support_ = 0;
  PlaneLayout layout_;
  std::vector<int32_t> offsets_;
  std::vector<uint16_t> phases_;
  std::vector<Exception> exceptions_;
  std::vector<uint32_t> row_first_;
  int tile_lanes_ = 0;
  std::vector<int32_t> tile_base_;
  std::vector<uint8_t> tile_rows_;
  int32_t max_offset_ = 0;
};

}  // namespace engine
}  // namespace rt_resample
