// Frame-rate and capture-to-output latency statistics with fixed memory: a histogram of 0.1 ms
// bins up to 10 s (longer latencies land in the last bin), reset per reporting window.
#pragma once

#include <vector>
#include <cstdint>
#include <string>

namespace platform {

class LatencyHistogram {
 public:
  static constexpr int kBins = 100000;       // 0.1 ms each
  static constexpr double kBinMs = 0.1;
  void add(int64_t latency_ns);
  void clear();
  uint64_t count() const { return count_; }
  // The q-quantile (0..1) in milliseconds, at bin resolution (the bin's upper edge); 0 when empty.
  double quantile_ms(double q) const;

 private:
  std::vector<uint32_t> bins_ = std::vector<uint32_t>(kBins);
  uint64_t count_ = 0;
};

// One reporting window (or the whole run).
struct StatsSnapshot {
  double seconds = 0;
  uint64_t frames = 0;   // frames that reached the sink
  uint64_t dropped = 0;  // cumulative: frames replaced in the queue by newer ones + driver gaps
  double p50_ms = 0;
  double p99_ms = 0;
  double fps() const { return seconds > 0 ? frames / seconds : 0; }
};

// "NN.N fps, latency p50 X ms p99 Y ms, dropped N"
std::string format_stats(const StatsSnapshot& s);

}  // namespace platform
