#include "rt_resample/engine/static_map.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace rt_resample {
namespace engine {

PlaneLayout plane_layout_for(int width, int height, int support, const CoordMap* map) {
  PlaneLayout l;
  l.width = width;
  l.height = height;
  // Room for every tap (and the fixed-point path's even-rounded pair fetch) of a position up to
  // 8 pixels outside the image: undistortion maps reach a little beyond the frame's edge.
  l.pad = support + 8;
  if (map) {
    // As far as the map reaches, within limits (markers like kOutsideCoordinate stay exceptions).
    const double limit = std::min(256.0, std::max(width, height) / 4.0);
    double reach = 0;
    for (std::size_t p = 0; p < map->x.size() && p < map->y.size(); ++p) {
      const double x = map->x[p], y = map->y[p];
      const double r = std::max({-x, x - (width - 1), -y, y - (height - 1)});
      if (r > reach && r <= limit) reach = r;
    }
    l.pad = std::max(l.pad, int(std::ceil(reach)) + support + 2);
  }
  // A whole number of 64-byte lines of float (and int32) samples: with the stride below, every
  // row's first image sample is then cache-line aligned, so the prefilter can write the plane
  // with streaming stores.
  l.pad = (l.pad + 15) / 16 * 16;
  // Vector loops run up to one vector (<= 64 lanes on any target) past the last column; a stride
  // in whole cache lines of any element size keeps rows aligned alike.
  // Tiles load two vectors from a window's first column: slack of 2 * 64 lanes past the padding.
  const std::ptrdiff_t need = std::ptrdiff_t(width) + 2 * l.pad + 128;
  l.stride = (need + 63) / 64 * 64;
  return l;
}

namespace {
// The first tap of a run of taps reduced by the border rule's period, so it fits an int16 and the
// extended taps are unchanged: half-symmetric extension has period 2n, whole-symmetric 2n - 2,
// clamp none (every tap beyond an end reads the end sample).
int64_t reduce_tap(int64_t k, int n, int taps, Border mode) {
  if (mode == Border::kClamp) return std::min<int64_t>(std::max<int64_t>(k, -taps), n);
  const int64_t period = mode == Border::kWholeSymmetric ? (n > 1 ? 2 * int64_t(n) - 2 : 1) : 2 * int64_t(n);
  int64_t r = k % period;
  return r < 0 ? r + period : r;
}
}  // namespace

StaticMap::StaticMap(const CoordMap& map, int support, const PlaneLayout& layout,
                     BorderSpec border)
    : width_(map.width), height_(map.height), support_(support), layout_(layout) {
  const std::size_t n = std::size_t(map.width) * std::size_t(map.height);
  if (map.width <= 0 || map.height <= 0 || map.x.size() != n || map.y.size() != n)
    throw std::invalid_argument("StaticMap: the map's x/y sizes do not match its width x height");
  if (support < 1 || support > 16) throw std::invalid_argument("StaticMap: kernel support must be 1..16");
  if (layout.width > 16000 || layout.height > 16000 || map.width > 16000 || map.height > 16000)
    throw std::invalid_argument("StaticMap: images up to 16000 x 16000");
  offsets_.resize(n);
  phases_.resize(n);
  row_first_.resize(std::size_t(height_) + 1);
  const double half = 0.5 * support;
  const int even_support = (support + 1) / 2 * 2;  // the fixed path fetches taps in pairs
  max_offset_ = int32_t(layout.index(layout.width + layout.pad - even_support, layout.height + layout.pad - support));
  for (int j = 0; j < height_; ++j) {
    row_first_[j] = uint32_t(exceptions_.size());
    for (int i = 0; i < width_; ++i) {
      const std::size_t p = std::size_t(j) * width_ + i;
      const double x = map.x[p], y = map.y[p];
      if (!std::isfinite(x) || !std::isfinite(y) || std::fabs(x) > 1e8 || std::fabs(y) > 1e8)
        throw std::invalid_argument("StaticMap: non-finite or out-of-range map coordinate at output pixel (" +
                                    std::to_string(i) + ", " + std::to_string(j) + ")");
      // Taps from the exact position, the phase to the nearest 1/256 (ties up) but never
      // carried into the next tap: a carry would evaluate phi on the far side of a piece
      // boundary, and for discontinuous kernels (sacht-quadratic, regularity -1) that is the far
      // side of a jump, tens of LSB away from the exact reconstruction. Clamped, the phase error
      // stays <= 1/256 px on the right side of every piece boundary.
      const double fx = std::floor(x - half), fy = std::floor(y - half);
      const int64_t kx = int64_t(fx) + 1, ky = int64_t(fy) + 1;
      const int px = std::min(int(std::floor((x - half - fx) * kPhases + 0.5)), kPhases - 1);
      const int py = std::min(int(std::floor((y - half - fy) * kPhases + 0.5)), kPhases - 1);
      const int64_t qx = (kx - 1) * kPhases + px, qy = (ky - 1) * kPhases + py;
      phases_[p] = uint16_t(px | (py << 8));
      bool outside = false;
      if (border.mode == Border::kConstant) {
        const double xq = double(qx) / kPhases + half, yq = double(qy) / kPhases + half;
        outside = !(xq >= -0.5 && xq <= layout.width - 0.5 && yq >= -0.5 && yq <= layout.height - 0.5);
      }
      const bool inside_pad = kx >= -layout.pad && kx + even_support - 1 < layout.width + layout.pad &&
                              ky >= -layout.pad && ky + support - 1 < layout.height + layout.pad;
      if (outside || !inside_pad) {
        const Border mode = border.mode == Border::kConstant ? Border::kHalfSymmetric : border.mode;
        const int64_t rx = reduce_tap(kx, layout.width, support, mode);
        const int64_t ry = reduce_tap(ky, layout.height, support, mode);
        offsets_[p] = int32_t((uint32_t(uint16_t(int16_t(ry))) << 16) | uint32_t(uint16_t(int16_t(rx))));
        const int16_t kind = outside ? 1 : 0;
        if (!exceptions_.empty() && exceptions_.size() > row_first_[j] && exceptions_.back().outside == kind &&
            exceptions_.back().pixel + exceptions_.back().count == int32_t(p) && exceptions_.back().count < 32767) {
          ++exceptions_.back().count;
        } else {
          exceptions_.push_back({int32_t(p), 1, kind});
        }
      } else {
        offsets_[p] = int32_t(layout.index(int(kx), int(ky)));
      }
    }
  }
  row_first_[height_] = uint32_t(exceptions_.size());
}

void StaticMap::plan_tiles(int lanes) {
  tile_lanes_ = lanes;
  tile_base_.clear();
  tile_rows_.clear();
  if (lanes < 2) {
    tile_lanes_ = 0;
    return;
  }
  const int chunks = chunks_per_row();
  tile_base_.assign(std::size_t(chunks) * height_, 0);
  tile_rows_.assign(std::size_t(chunks) * height_, 0);
  const std::ptrdiff_t S = layout_.stride;
  for (int j = 0; j < height_; ++j) {
    // Exception pixels of this row, to exclude their chunks.
    std::vector<char> ex(std::size_t(width_), 0);
    for (std::size_t e = row_first_[j]; e < row_first_[j + 1]; ++e)
      for (int t = 0; t < exceptions_[e].count; ++t) ex[std::size_t(exceptions_[e].pixel - j * width_ + t)] = 1;
    for (int c = 0; c < chunks; ++c) {
      const int i0 = c * lanes;
      if (i0 + lanes > width_) continue;  // the row's partial tail: gather path
      int64_t xmin = INT64_MAX, xmax = INT64_MIN, ymin = INT64_MAX, ymax = INT64_MIN;
      bool ok = true;
      for (int i = i0; i < i0 + lanes && ok; ++i) {
        if (ex[std::size_t(i)]) ok = false;
        const int32_t o = offsets_[std::size_t(j) * width_ + i];
        const int64_t y = o / S, x = o % S;
        xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
      }
      if (!ok || xmax - xmin + support_ > 2 * lanes || ymax - ymin + 1 > kMaxTileRows) continue;
      tile_base_[std::size_t(j) * chunks + c] = int32_t(ymin * S + xmin);
      tile_rows_[std::size_t(j) * chunks + c] = uint8_t(ymax - ymin + 1);
    }
  }
}

double StaticMap::tile_fraction() const {
  if (tile_rows_.empty()) return 0.0;
  std::size_t n = 0;
  for (uint8_t r : tile_rows_) n += r != 0;
  return double(n) / double(tile_rows_.size());
}

bool StaticMap::is_exception(std::size_t pixel) const {
  const int j = int(pixel / std::size_t(width_));
  for (std::size_t e = row_first_[j]; e < row_first_[j + 1]; ++e) {
    const Exception& x = exceptions_[e];
    if (pixel >= std::size_t(x.pixel) && pixel < std::size_t(x.pixel) + std::size_t(x.count)) return true;
  }
  return false;
}

std::size_t StaticMap::bytes() const {
  return offsets_.size() * sizeof(int32_t) + phases_.size() * sizeof(uint16_t) +
         exceptions_.size() * sizeof(Exception) + row_first_.size() * sizeof(uint32_t) +
         tile_base_.size() * sizeof(int32_t) + tile_rows_.size();
}

double StaticMap::bytes_per_pixel() const {
  return offsets_.empty() ? 0.0 : double(bytes()) / double(offsets_.size());
}

CoordMap StaticMap::quantized_positions() const {
  // Exceptions give their reduced first tap: the same extended taps, so the same reconstruction
  // (outside pixels of Border::kConstant are placed far outside, where the reference fills too).
  CoordMap m;
  m.width = width_;
  m.height = height_;
  m.x.resize(offsets_.size());
  m.y.resize(offsets_.size());
  const double half = 0.5 * support_;
  std::vector<char> kind(offsets_.size(), 0);  // 1 border rule, 2 outside
  for (const Exception& e : exceptions_)
    for (int t = 0; t < e.count; ++t) kind[std::size_t(e.pixel) + t] = char(e.outside ? 2 : 1);
  for (std::size_t p = 0; p < offsets_.size(); ++p) {
    const int32_t o = offsets_[p];
    int kx, ky;
    if (kind[p]) {
      kx = first_tap_x(o);
      ky = first_tap_y(o);
    } else {
      ky = int(o / layout_.stride) - layout_.pad;
      kx = int(o % layout_.stride) - layout_.pad;
    }
    const int px = phases_[p] & 255, py = phases_[p] >> 8;
    m.x[p] = kind[p] == 2 ? -1e7 : (kx - 1) + px / double(kPhases) + half;
    m.y[p] = kind[p] == 2 ? -1e7 : (ky - 1) + py / double(kPhases) + half;
  }
  return m;
}

}  // namespace engine
}  // namespace rt_resample
