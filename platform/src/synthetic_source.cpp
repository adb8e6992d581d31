#include "platform/synthetic_source.h"

#include <time.h>

#include <cstring>

#include "platform/frame_decoder.h"

namespace platform {

namespace {
constexpr int kPeriod = 64;      // horizontal period of the pattern
constexpr int kSpeed = 3;        // pixels per frame, to the right
constexpr int kCodeRows = 8;     // rows carrying the frame number
constexpr int kCodeCell = 8;     // width of one bit cell
constexpr int kCodeBits = 32;

// Pattern value at phase u (0..kPeriod-1) of row y, channel c (no frame-number code).
uint8_t pattern(int u, int y, int c) {
  const int band = (y % 96) / 24;
  if (band == 3) {  // smooth gradients: linear in u and y
    const int r = y % 96 - 72;
    return uint8_t(c == 0 ? u * 4 : c == 1 ? r * 10 : 255 - u * 4);
  }
  const int cell = 1 << band;  // 1, 2, 4 px checkerboards
  const uint8_t check = (((u / cell) + (y / cell)) & 1) ? 255 : 0;
  return uint8_t(c == 0 ? check : c == 1 ? 255 - check : (u * 4) & 255);
}

int phase(int x, uint64_t n) {
  const int64_t shift = int64_t(n % kPeriod) * kSpeed;
  return int(((int64_t(x) - shift) % kPeriod + kPeriod) % kPeriod);
}
}  // namespace

uint8_t synthetic_pattern_value(int x, int y, int c, uint64_t n) {
  if (y < kCodeRows && x < kCodeBits * kCodeCell) {
    const int bit = kCodeBits - 1 - x / kCodeCell;
    return ((n >> bit) & 1) ? 255 : 0;
  }
  return pattern(phase(x, n), y, c);
}

int64_t read_synthetic_frame_number(const uint8_t* row, int width, int channels) {
  if (width < kCodeBits * kCodeCell) return -1;
  uint64_t n = 0;
  for (int b = 0; b < kCodeBits; ++b) {
    // Centre of the cell, first channel: far from the cell edges a warp keeps it black or white.
    const int v = row[(b * kCodeCell + kCodeCell / 2) * channels];
    if (v > 64 && v < 192) return -1;
    n = (n << 1) | (v >= 192 ? 1u : 0u);
  }
  return int64_t(n);
}

SyntheticSource::SyntheticSource(SourceRequest request) : request_(request) {}

void SyntheticSource::start() {
  size_ = request_.size.width > 0 ? request_.size : kDefaultSize;
  if (size_.width < kCodeBits * kCodeCell || size_.height < kCodeRows)
    throw SourceError(SourceErrorKind::kUnsupported,
                      "synthetic: the size must be at least 256x8 (the frame-number code needs it)");
  format_ = request_.format.value_or(PixelFormat::kRGB24);
  if (format_ == PixelFormat::kMJPEG) {
    notes_ = "synthetic: mjpeg is not generated, using rgb24";
    format_ = PixelFormat::kRGB24;
  }
  channels_ = working_channels(format_);
  // The tile holds one extra period so that any phase is a plain offset into it.
  const int tile_w = size_.width + kPeriod;
  tile_stride_ = size_t(tile_w) * channels_;
  tile_.assign(tile_stride_ * size_.height, 0);
  for (int y = 0; y < size_.height; ++y)
    for (int t = 0; t < tile_w; ++t)
      for (int c = 0; c < channels_; ++c)
        tile_[y * tile_stride_ + t * channels_ + c] = pattern(t % kPeriod, y, channels_ == 1 ? 1 : c);
  const bool encoded = format_ != PixelFormat::kRGB24 && format_ != PixelFormat::kGREY;
  for (int k = 0; k < kRing; ++k) {
    frame_[k].assign(k == 0 || !encoded ? packed_frame_bytes(PixelFormat::kRGB24, size_.width, size_.height) : 0, 0);
    encoded_[k].clear();
  }
  if (format_ == PixelFormat::kGREY16) {  // the grey pattern scaled to 16 bits (v * 257)
    for (auto& e : encoded_) e.assign(packed_frame_bytes(format_, size_.width, size_.height), 0);
  } else if (encoded) {
    encoder_.prepare({size_.width, size_.height, 3}, format_);
    for (auto& e : encoded_) e.assign(encoder_.frame_bytes(), 0);
  }
  next_ = 0;
  held_.reset();
  next_due_ns_ = monotonic_ns();
}

AcquireStatus SyntheticSource::acquire(Frame& frame, int timeout_ms) {
  if (request_.fps > 0) {
    const int64_t now = monotonic_ns();
    if (next_due_ns_ - now > int64_t(timeout_ms) * 1000000) {
      timespec ts{timeout_ms / 1000, (timeout_ms % 1000) * 1000000L};
      nanosleep(&ts, nullptr);
      return AcquireStatus::kTimeout;
    }
    if (next_due_ns_ > now) {
      timespec due{time_t(next_due_ns_ / 1000000000), long(next_due_ns_ % 1000000000)};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, nullptr);
    }
    next_due_ns_ += int64_t(1e9 / request_.fps);
    // After a long stall, do not burst to catch up.
    if (monotonic_ns() - next_due_ns_ > 1000000000) next_due_ns_ = monotonic_ns();
  }
  const uint64_t n = next_++;
  const bool encoded = !encoded_[0].empty();
  const int k = held_.take(n);
  std::vector<uint8_t>& rgb = frame_[encoded ? 0 : k];
  std::vector<uint8_t>& out = encoded_[k];
  const size_t row_bytes = size_t(size_.width) * channels_;
  // Phase of pixel 0 is (-kSpeed n) mod kPeriod: start the copy that far into the tile.
  const size_t offset = size_t(phase(0, n)) * channels_;
  for (int y = 0; y < size_.height; ++y) {
    uint8_t* dst = rgb.data() + y * row_bytes;
    std::memcpy(dst, tile_.data() + y * tile_stride_ + offset, row_bytes);
    if (y < kCodeRows)
      for (int b = 0; b < kCodeBits; ++b)
        std::memset(dst + b * kCodeCell * channels_, ((n >> (kCodeBits - 1 - b)) & 1) ? 255 : 0,
                    size_t(kCodeCell) * channels_);
  }
  frame = Frame{};
  frame.format = format_;
  frame.width = size_.width;
  frame.height = size_.height;
  frame.sequence = n;
  frame.buffer_index = k;
  if (!encoded) {
    frame.plane[0] = rgb.data();
    frame.stride[0] = row_bytes;
    frame.bytes_used = rgb.size();
  } else {
    if (format_ == PixelFormat::kGREY16) {
      for (size_t i = 0; i < size_t(size_.width) * size_.height; ++i) {
        const uint16_t v = uint16_t(rgb[i] * 257);
        std::memcpy(out.data() + 2 * i, &v, 2);
      }
    } else {
      encoder_.encode(rt_resample::interleaved_view<const uint8_t>(rgb.data(), size_.width, size_.height, 3), out.data());
    }
    set_packed_planes(frame, out.data());
    frame.bytes_used = out.size();
  }
  frame.capture_ns = monotonic_ns();
  return AcquireStatus::kFrame;
}

std::string SyntheticSource::describe() const {
  std::string s = "synthetic " + to_string(size_) + " " + pixel_format_name(format_) + ", ";
  s += request_.fps > 0 ? std::to_string(request_.fps).substr(0, std::to_string(request_.fps).find('.') + 2) + " fps" : "unpaced";
  return s;
}

}  // namespace platform
