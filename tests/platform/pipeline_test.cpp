// The live pipeline on the synthetic source: frame counts, sequence numbers read back from the
// frames, latest-frame-wins, no allocation in the steady state, clean stops, stuck and vanishing
// sources (a scripted FrameSource: the real V4L2 driver paths are in the vm test).
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>
#include <thread>

#include "platform/latency_stats.h"
#include "platform/latest_frame_queue.h"
#include "platform/pipeline.h"
#include "platform/synthetic_source.h"

using namespace platform;

// Counts heap allocations while armed (all threads).
static std::atomic<bool> g_count_allocations{false};
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  if (g_count_allocations.load(std::memory_order_relaxed)) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

// A processor with a known output: the input with every sample inverted (255 - v).
class InvertProcessor : public FrameProcessor {
 public:
  ImageFormat prepare(const ImageFormat& input) override { return input; }
  void process(rt_resample::ImageView<const uint8_t> in, rt_resample::ImageView<uint8_t> out) override {
    for (int y = 0; y < in.height; ++y)
      for (int x = 0; x < in.width; ++x)
        for (int c = 0; c < in.channels; ++c) out.at(x, y, c) = uint8_t(255 - in.at(x, y, c));
    if (delay_ms) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  }
  std::string describe() const override { return "invert"; }
  int delay_ms = 0;
};

// Records what reaches it: the frame numbers decoded from the (inverted) code rows.
class RecordingSink : public FrameSink {
 public:
  void open(const ImageFormat& f, double) override {
    format = f;
    numbers.reserve(100000);
    inverted.assign(size_t(f.width) * f.channels, 0);
  }
  void write(rt_resample::ImageView<const uint8_t> image, uint64_t sequence) override {
    const uint8_t* row = &image.at(0, 4);
    for (size_t i = 0; i < inverted.size(); ++i) inverted[i] = uint8_t(255 - row[i]);
    if (numbers.size() < numbers.capacity())
      numbers.push_back({sequence, read_synthetic_frame_number(inverted.data(), format.width, format.channels)});
  }
  std::string describe() const override { return "recording"; }
  ImageFormat format;
  std::vector<std::pair<uint64_t, int64_t>> numbers;
  std::vector<uint8_t> inverted;
};

// A source that delivers `good` frames, then fails the way the script says.
class ScriptedSource : public FrameSource {
 public:
  enum class Then { kVanish, kStall, kEnd };
  ScriptedSource(int good, Then then) : good_(good), then_(then) {}
  void start() override { pixels_.assign(64 * 16 * 3, 100); }
  AcquireStatus acquire(Frame& f, int timeout_ms) override {
    if (n_ >= uint64_t(good_)) {
      if (then_ == Then::kVanish) throw SourceError(SourceErrorKind::kVanished, "scripted: device went away (ENODEV)");
      if (then_ == Then::kEnd) return AcquireStatus::kEnd;
      std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
      return AcquireStatus::kTimeout;
    }
    f = Frame{};
    f.format = PixelFormat::kRGB24;
    f.width = 64;
    f.height = 16;
    set_packed_planes(f, pixels_.data());
    f.sequence = n_++;
    f.capture_ns = monotonic_ns();
    return AcquireStatus::kFrame;
  }
  void release(const Frame&) override {}
  void stop() override { ++stops; }
  PixelFormat format() const override { return PixelFormat::kRGB24; }
  Size size() const override { return {64, 16}; }
  std::string describe() const override { return "scripted"; }
  bool live() const override { return false; }  // pulled: every good frame is delivered
  int stops = 0;

 private:
  int good_;
  Then then_;
  uint64_t n_ = 0;
  std::vector<uint8_t> pixels_;
};

}  // namespace

TEST_CASE("synthetic source: content is the documented pattern, scrolling 3 px per frame") {
  SourceRequest req;
  req.size = {320, 100};
  SyntheticSource src(req);
  src.start();
  CHECK(src.size() == Size{320, 100});
  CHECK(!src.live());
  for (uint64_t n = 0; n < 3; ++n) {
    Frame f;
    REQUIRE(src.acquire(f, 100) == AcquireStatus::kFrame);
    CHECK(f.sequence == n);
    int mismatches = 0;
    for (int y = 0; y < 100; ++y)
      for (int x = 0; x < 320; ++x)
        for (int c = 0; c < 3; ++c)
          mismatches += f.plane[0][y * f.stride[0] + x * 3 + c] != synthetic_pattern_value(x, y, c, n);
    CHECK(mismatches == 0);
    CHECK(read_synthetic_frame_number(f.plane[0] + 2 * f.stride[0], 320, 3) == int64_t(n));
    src.release(f);
  }
  // Motion: frame n+1 at x + 3 shows what frame n showed at x (below the code rows).
  for (int x = 0; x < 200; ++x) CHECK(synthetic_pattern_value(x + 3, 50, 0, 8) == synthetic_pattern_value(x, 50, 0, 7));
  // High frequency: the 1-px checkerboard band alternates at every pixel.
  CHECK(synthetic_pattern_value(10, 9, 0, 0) != synthetic_pattern_value(11, 9, 0, 0));
}

TEST_CASE("latest-frame-wins queue: the newest frame survives, drops are counted") {
  LatestFrameQueue q(16, 1);
  for (uint64_t s = 0; s < 3; ++s) {
    Slot* w = q.begin_write();
    w->frame.sequence = s;
    q.commit_write(w);
  }
  CHECK(q.dropped() == 2);
  Slot* r = q.begin_read(10);
  REQUIRE(r);
  CHECK(r->frame.sequence == 2);
  q.end_read(r);
  CHECK(q.begin_read(10) == nullptr);
  // Pulled mode: with one pending frame, there is no room for a second.
  Slot* a = q.begin_write_wait(10);
  REQUIRE(a);
  q.commit_write(a);
  CHECK(q.begin_write_wait(10) == nullptr);
  q.close();
  CHECK(q.begin_read(10) != nullptr);
}

TEST_CASE("latency histogram quantiles and the stats line") {
  LatencyHistogram h;
  for (int i = 1; i <= 100; ++i) h.add(int64_t(i) * 1000000);  // 1..100 ms
  CHECK(h.quantile_ms(0.5) == doctest::Approx(50.1).epsilon(0.01));
  CHECK(h.quantile_ms(0.99) == doctest::Approx(99.1).epsilon(0.01));
  StatsSnapshot s;
  s.seconds = 2;
  s.frames = 61;
  s.p50_ms = 3.24;
  s.p99_ms = 7.0;
  s.dropped = 5;
  CHECK(format_stats(s) == "30.5 fps, latency p50 3.2 ms p99 7.0 ms, dropped 5");
}

TEST_CASE("pipeline: --frames N delivers exactly N frames, in order, unpaced and without drops") {
  SourceRequest req;
  req.size = {320, 64};
  SyntheticSource src(req);
  InvertProcessor proc;
  RecordingSink sink;
  PipelineOptions opt;
  opt.max_frames = 40;
  Pipeline p(src, proc, sink, opt);
  p.start();
  while (!p.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const PipelineResult r = p.join();
  CHECK(!r.failed);
  CHECK(r.processed == 40);
  CHECK(r.queue_dropped == 0);
  CHECK(r.sequence_gaps == 0);
  REQUIRE(sink.numbers.size() == 40);
  for (size_t i = 0; i < sink.numbers.size(); ++i) {
    CHECK(sink.numbers[i].first == i);
    CHECK(sink.numbers[i].second == int64_t(i));  // what the frame itself says, after processing
  }
}

TEST_CASE("pipeline: a live source faster than processing drops the oldest frames, never blocks") {
  SourceRequest req;
  req.size = {320, 64};
  req.fps = 400;  // paced, hence live
  SyntheticSource src(req);
  InvertProcessor proc;
  proc.delay_ms = 20;  // ~50 fps processing
  RecordingSink sink;
  PipelineOptions opt;
  opt.max_frames = 15;
  Pipeline p(src, proc, sink, opt);
  p.start();
  while (!p.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const PipelineResult r = p.join();
  CHECK(!r.failed);
  CHECK(r.processed == 15);
  CHECK(r.queue_dropped > 30);
  // Delivered frames are increasing and each is the newest available: consecutive ones skip frames.
  for (size_t i = 1; i < sink.numbers.size(); ++i) CHECK(sink.numbers[i].second > sink.numbers[i - 1].second);
  CHECK(sink.numbers.back().second - sink.numbers.front().second > 30);
}

TEST_CASE("pipeline: no heap allocation per frame in the steady state") {
  SourceRequest req;
  req.size = {640, 360};
  for (PixelFormat pf : {PixelFormat::kRGB24, PixelFormat::kYUYV, PixelFormat::kNV12, PixelFormat::kGREY}) {
    CAPTURE(pixel_format_name(pf));
    req.format = pf;
    SyntheticSource src(req);
    InvertProcessor proc;
    RecordingSink sink;
    Pipeline p(src, proc, sink, PipelineOptions{});
    p.start();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // warm-up
    const uint64_t before = p.take_window().frames;
    g_allocations = 0;
    g_count_allocations = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    g_count_allocations = false;
    const uint64_t frames = p.take_window().frames;
    p.request_stop();
    const PipelineResult r = p.join();
    CHECK(!r.failed);
    CHECK(before + frames > 10);
    CHECK(frames > 5);
    CHECK(g_allocations.load() == 0);
  }
}

TEST_CASE("pipeline: request_stop ends a running pipeline promptly and stops the source") {
  SourceRequest req;
  req.size = {320, 64};
  req.fps = 30;
  SyntheticSource src(req);
  InvertProcessor proc;
  RecordingSink sink;
  Pipeline p(src, proc, sink, PipelineOptions{});
  p.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  const auto t0 = std::chrono::steady_clock::now();
  p.request_stop();
  const PipelineResult r = p.join();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  CHECK(!r.failed);
  CHECK(ms < 1000);
  CHECK(r.processed >= 2);
}

TEST_CASE("pipeline: a vanishing source fails the run with the reason, and is stopped") {
  ScriptedSource src(5, ScriptedSource::Then::kVanish);
  InvertProcessor proc;
  RecordingSink sink;
  Pipeline p(src, proc, sink, PipelineOptions{});
  p.start();
  const auto t0 = std::chrono::steady_clock::now();
  while (!p.finished() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const PipelineResult r = p.join();
  CHECK(r.failed);
  CHECK(r.source_error);
  CHECK(r.source_error_kind == SourceErrorKind::kVanished);
  CHECK(r.error.find("ENODEV") != std::string::npos);
  CHECK(r.processed <= 5);  // frames still pending at the failure are not processed
  CHECK(src.stops >= 1);
}

TEST_CASE("pipeline: a stuck source is reported after the timeout, not waited for forever") {
  ScriptedSource src(3, ScriptedSource::Then::kStall);
  InvertProcessor proc;
  RecordingSink sink;
  PipelineOptions opt;
  opt.stall_timeout_ms = 400;
  Pipeline p(src, proc, sink, opt);
  const auto t0 = std::chrono::steady_clock::now();
  p.start();
  while (!p.finished() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const PipelineResult r = p.join();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  CHECK(r.failed);
  CHECK(r.source_error_kind == SourceErrorKind::kStuck);
  CHECK(ms >= 400);
  CHECK(ms < 2000);
}

TEST_CASE("pipeline: a finite source ends the run cleanly") {
  ScriptedSource src(7, ScriptedSource::Then::kEnd);
  InvertProcessor proc;
  RecordingSink sink;
  Pipeline p(src, proc, sink, PipelineOptions{});
  p.start();
  while (!p.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const PipelineResult r = p.join();
  CHECK(!r.failed);
  CHECK(r.processed == 7);
}

TEST_CASE("pipeline: a CPU that does not exist is refused before anything starts") {
  SyntheticSource src(SourceRequest{});
  InvertProcessor proc;
  RecordingSink sink;
  PipelineOptions opt;
  opt.processing_cpu = 4000;
  Pipeline p(src, proc, sink, opt);
  CHECK_THROWS_AS(p.start(), std::invalid_argument);
}
