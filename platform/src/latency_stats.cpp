#include "platform/latency_stats.h"

#include <algorithm>
#include <cstdio>

namespace platform {

void LatencyHistogram::add(int64_t latency_ns) {
  int64_t bin = latency_ns / 100000;  // 0.1 ms
  if (bin < 0) bin = 0;
  if (bin >= kBins) bin = kBins - 1;
  ++bins_[size_t(bin)];
  ++count_;
}

void LatencyHistogram::clear() {
  if (count_ == 0) return;
  std::fill(bins_.begin(), bins_.end(), 0u);
  count_ = 0;
}

double LatencyHistogram::quantile_ms(double q) const {
  if (count_ == 0) return 0;
  // The smallest bin whose cumulative count reaches ceil(q * count).
  uint64_t need = uint64_t(q * double(count_) + 0.999999);
  if (need < 1) need = 1;
  uint64_t seen = 0;
  for (int i = 0; i < kBins; ++i) {
    seen += bins_[size_t(i)];
    if (seen >= need) return (i + 1) * kBinMs;
  }
  return kBins * kBinMs;
}

std::string format_stats(const StatsSnapshot& s) {
  char line[160];
  std::snprintf(line, sizeof line, "%.1f fps, latency p50 %.1f ms p99 %.1f ms, dropped %llu", s.fps(),
                s.p50_ms, s.p99_ms, static_cast<unsigned long long>(s.dropped));
  return line;
}

}  // namespace platform
