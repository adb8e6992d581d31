// The live pipeline on the synthetic source: frame counts, sequence numbers read back from the
// frames, latest-frame-wins, no allocation in the steady state, clean stops, faults: stuck,
// vanishing, failing (EIO) and pausing sources (a scripted FrameSource), a consumer slower than the
// camera (slow_consumer.h). The real V4L2 driver's faults are in the vm test.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <new>
#include <thread>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <unistd.h>

#include "platform/latency_stats.h"
#include "platform/latest_frame_queue.h"
#include "platform/pipeline.h"
#include "platform/synthetic_source.h"
#include "platform/warp_processor.h"
#include "platform/y4m.h"
#include "rt_resample/kernels.h"
#include "rt_resample/warps.h"
#include "slow_consumer.h"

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

namespace eng = rt_resample::engine;

// Bytes per row and rows of plane p of an 8-bit engine frame.
std::pair<size_t, int> plane_extent(eng::PixelFormat f, int p, int w, int h) {
  switch (f) {
    case eng::PixelFormat::kRgb24:
    case eng::PixelFormat::kBgr24: return {size_t(3 * w), h};
    case eng::PixelFormat::kYuyv: return {size_t(2 * w), h};
    case eng::PixelFormat::kNv12: return {size_t(w), p == 0 ? h : h / 2};
    case eng::PixelFormat::kI420: return {size_t(p == 0 ? w : w / 2), p == 0 ? h : h / 2};
    case eng::PixelFormat::kGray16: return {size_t(2 * w), h};
    default: return {size_t(w), h};
  }
}

// A processor with a known output: the input with every sample inverted (255 - v), any 8-bit format.
class InvertProcessor : public FrameProcessor {
 public:
  bool accepts(eng::PixelFormat f) const override { return eng::sample_bytes(f) == 1; }
  FrameFormat prepare(const FrameFormat& input) override { return input; }
  void process(const eng::ConstFrameView& in, const eng::FrameView& out) override {
    for (int p = 0; p < eng::plane_count(in.format); ++p) {
      const auto [row, rows] = plane_extent(in.format, p, in.width, in.height);
      for (int y = 0; y < rows; ++y)
        for (size_t x = 0; x < row; ++x) out.plane[p][y * out.stride[p] + std::ptrdiff_t(x)] = uint8_t(255 - in.plane[p][y * in.stride[p] + std::ptrdiff_t(x)]);
    }
    if (hold) hold();
  }
  std::string describe() const override { return "invert"; }
  // Runs at the end of every process(): lets a test make processing last until something has
  // happened (counted, not timed).
  std::function<void()> hold;
};

// Records what reaches it: the frame numbers decoded from the (inverted) code rows of RGB / grey
// frames (-1 for the other formats), and a count other threads can wait on.
class RecordingSink : public FrameSink {
 public:
  using FrameSink::open;
  using FrameSink::write;
  void open(const FrameFormat& f, double) override {
    format = f;
    numbers.reserve(100000);
    inverted.assign(size_t(f.width) * 3, 0);
  }
  void write(const eng::ConstFrameView& frame, uint64_t sequence) override {
    int64_t number = -1;
    const int channels = frame.format == eng::PixelFormat::kGray8 ? 1 : frame.format == eng::PixelFormat::kRgb24 ? 3 : 0;
    if (channels) {
      const uint8_t* row = frame.plane[0] + 4 * frame.stride[0];
      for (size_t i = 0; i < size_t(frame.width) * channels; ++i) inverted[i] = uint8_t(255 - row[i]);
      number = read_synthetic_frame_number(inverted.data(), format.width, channels);
    }
    if (numbers.size() < numbers.capacity()) numbers.push_back({sequence, number});
    written.fetch_add(1);
  }
  std::string describe() const override { return "recording"; }
  FrameFormat format;
  std::vector<std::pair<uint64_t, int64_t>> numbers;
  std::vector<uint8_t> inverted;
  std::atomic<uint64_t> written{0};
};

// The synthetic source behind a gate: a frame is delivered only for a token the test gives, so the
// test knows exactly which frames ran while it counted (not what passed in a time window). It
// also counts the frames it has out (acquired, not yet released).
class GatedSource : public FrameSource {
 public:
  GatedSource(SourceRequest request, bool can_hold) : inner_(request), can_hold_(can_hold) {}
  void start() override { inner_.start(); }
  AcquireStatus acquire(Frame& f, int timeout_ms) override {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] { return tokens_ > 0; }))
      return AcquireStatus::kTimeout;
    --tokens_;
    lock.unlock();
    const AcquireStatus s = inner_.acquire(f, timeout_ms);
    if (s == AcquireStatus::kFrame) {
      const int out = ++out_;
      int seen = max_out_.load();
      while (out > seen && !max_out_.compare_exchange_weak(seen, out)) {
      }
    }
    return s;
  }
  void release(const Frame& f) override {
    --out_;
    inner_.release(f);
  }
  void stop() override { inner_.stop(); }
  PixelFormat format() const override { return inner_.format(); }
  Size size() const override { return inner_.size(); }
  std::string describe() const override { return "gated " + inner_.describe(); }
  bool live() const override { return false; }
  int holdable_frames() const override { return can_hold_ ? inner_.holdable_frames() : 0; }
  void give(int n) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      tokens_ += n;
    }
    cv_.notify_all();
  }
  std::atomic<int> out_{0}, max_out_{0};

 private:
  SyntheticSource inner_;
  bool can_hold_;
  std::mutex mutex_;
  std::condition_variable cv_;
  int tokens_ = 0;
};

// The paced (live) synthetic source, counting the frames it has delivered so a test can wait for
// the source to have run a known number of frames ahead of processing.
class CountedLiveSource : public FrameSource {
 public:
  explicit CountedLiveSource(SourceRequest request) : inner_(request) {}
  void start() override { inner_.start(); }
  AcquireStatus acquire(Frame& f, int timeout_ms) override {
    const AcquireStatus s = inner_.acquire(f, timeout_ms);
    if (s == AcquireStatus::kFrame) delivered.fetch_add(1);
    return s;
  }
  void release(const Frame& f) override { inner_.release(f); }
  void stop() override { inner_.stop(); }
  PixelFormat format() const override { return inner_.format(); }
  Size size() const override { return inner_.size(); }
  std::string describe() const override { return "counted " + inner_.describe(); }
  bool live() const override { return inner_.live(); }
  int holdable_frames() const override { return inner_.holdable_frames(); }
  std::atomic<uint64_t> delivered{0};

 private:
  SyntheticSource inner_;
};

// A rotation about the image centre, as rt-camera's --warp rotate:DEG builds it.
struct CoordMap_for_test {
  rt_resample::CoordMap map;
};
CoordMap_for_test rotation_map(int w, int h, double degrees) {
  return {rt_resample::sample_map(w, h, rt_resample::projective_map(rt_resample::rotation(degrees, (w - 1) / 2.0, (h - 1) / 2.0), w, h))};
}

// Passes frames to another sink and counts them.
class CountingSink : public FrameSink {
 public:
  explicit CountingSink(FrameSink& inner) : inner_(inner) {}
  using FrameSink::open;
  using FrameSink::write;
  void open(const FrameFormat& f, double fps) override { inner_.open(f, fps); }
  void write(const eng::ConstFrameView& frame, uint64_t sequence) override {
    inner_.write(frame, sequence);
    written.fetch_add(1);
  }
  void close() override { inner_.close(); }
  std::string describe() const override { return "counting " + inner_.describe(); }
  std::atomic<uint64_t> written{0};

 private:
  FrameSink& inner_;
};

bool wait_for_count(const std::atomic<uint64_t>& n, uint64_t want) {
  const auto t0 = std::chrono::steady_clock::now();
  while (n.load() < want) {
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(30)) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

// A source that delivers `good` frames, then fails the way the script says (kPause: delivers
// nothing for pause_ms, then `good` more frames, then ends).
class ScriptedSource : public FrameSource {
 public:
  enum class Then { kVanish, kStall, kEnd, kIoError, kPause };
  ScriptedSource(int good, Then then, int pause_ms = 0) : good_(good), then_(then), pause_ms_(pause_ms) {}
  void start() override { pixels_.assign(64 * 16 * 3, 100); }
  AcquireStatus acquire(Frame& f, int timeout_ms) override {
    if (then_ == Then::kPause && n_ == uint64_t(good_)) {
      if (!pause_started_) pause_start_ = std::chrono::steady_clock::now(), pause_started_ = true;
      const auto end = pause_start_ + std::chrono::milliseconds(pause_ms_);
      if (std::chrono::steady_clock::now() < end) {
        std::this_thread::sleep_until(std::min(end, std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms)));
        return AcquireStatus::kTimeout;
      }
    } else if (n_ >= uint64_t(then_ == Then::kPause ? 2 * good_ : good_)) {
      if (then_ == Then::kVanish) throw SourceError(SourceErrorKind::kVanished, "scripted: device went away (ENODEV)");
      if (then_ == Then::kIoError)
        throw SourceError(SourceErrorKind::kIo, "scripted: VIDIOC_DQBUF: Input/output error (an error in the driver or the hardware)");
      if (then_ == Then::kEnd || then_ == Then::kPause) return AcquireStatus::kEnd;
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
  int pause_ms_;
  bool pause_started_ = false;
  std::chrono::steady_clock::time_point pause_start_;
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
  CountedLiveSource src(req);
  InvertProcessor proc;
  // Each frame's processing lasts until the source has delivered 4 more frames (counted, so
  // "faster" holds on any machine): the queue of one keeps the newest, >= 3 are dropped per frame.
  proc.hold = [&] { REQUIRE(wait_for_count(src.delivered, src.delivered.load() + 4)); };
  RecordingSink sink;
  PipelineOptions opt;
  opt.max_frames = 15;
  Pipeline p(src, proc, sink, opt);
  p.start();
  while (!p.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const PipelineResult r = p.join();
  CHECK(!r.failed);
  CHECK(r.processed == 15);
  CHECK(r.queue_dropped >= 3 * 14);
  // Delivered frames are increasing and each is the newest available: consecutive ones skip frames.
  for (size_t i = 1; i < sink.numbers.size(); ++i) CHECK(sink.numbers[i].second > sink.numbers[i - 1].second + 3);
  CHECK(sink.numbers.back().second - sink.numbers.front().second >= 4 * 14);
}

TEST_CASE("pipeline: no heap allocation per frame in the steady state, counted over frames the test drives") {
  SourceRequest req;
  req.size = {640, 360};
  const CoordMap_for_test map = rotation_map(640, 360, 4.0);
  for (PixelFormat pf : {PixelFormat::kRGB24, PixelFormat::kYUYV, PixelFormat::kNV12, PixelFormat::kI420,
                         PixelFormat::kGREY, PixelFormat::kBGR24, PixelFormat::kGREY16}) {
    for (bool hold : {true, false}) {
      CAPTURE(pixel_format_name(pf));
      CAPTURE(hold);
      req.format = pf;
      GatedSource src(req, hold);
      // The real engine on the YUV frames, and a Y4M sink that converts (NV12 -> I420, YUYV ->
      // 4:2:2 planar, RGB -> 4:4:4) into a file.
      EngineWarpProcessor proc(*rt_resample::find_kernel("sacht-quadratic"), map.map, Size{640, 360},
                               rt_resample::BorderSpec{rt_resample::Border::kConstant, 0.0});
      char path[] = "/tmp/qiwarp-pipeline-XXXXXX";
      const int fd = mkstemp(path);
      REQUIRE(fd >= 0);
      ::close(fd);
      std::remove(path);
      Y4MSink y4m(path);
      CountingSink sink(y4m);
      PipelineOptions opt;
      opt.stall_timeout_ms = 3600 * 1000;  // the gate idles the source between the test's steps
      Pipeline p(src, proc, sink, opt);
      p.start();
      CHECK(p.input_mode() == (hold ? Pipeline::Input::kView : Pipeline::Input::kCopy));
      CHECK(p.working_format().format == *engine_format(pf));
      src.give(5);  // warm-up: first-use allocations (thread-locals, lazy tables)
      REQUIRE(wait_for_count(sink.written, 5));
      g_allocations = 0;
      g_count_allocations = true;
      src.give(20);
      const bool all = wait_for_count(sink.written, 25);
      g_count_allocations = false;
      CHECK(all);
      CHECK(g_allocations.load() == 0);
      p.request_stop();
      const PipelineResult r = p.join();
      CHECK(!r.failed);
      CHECK(r.processed == 25);
      CHECK(src.out_.load() == 0);  // every held buffer went back to the source
      CHECK(src.max_out_.load() <= (hold ? SyntheticSource::kRing - 1 : 1));
      std::remove(path);
    }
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
  REQUIRE(wait_for_count(sink.written, 2));  // running: frames it has delivered, not a time window
  const uint64_t at_stop = sink.written.load();
  p.request_stop();
  const PipelineResult r = p.join();  // returns at all: the test's timeout guards the hang
  CHECK(!r.failed);
  // Promptly, counted in frames: at most the one in flight is finished, nothing pending after it.
  CHECK(r.processed >= at_stop);
  CHECK(r.processed <= at_stop + 1);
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
  CHECK(r.error.find("(timeout 400 ms)") != std::string::npos);
  CHECK(r.processed == 3);
  // Not before the timeout; how much later depends on the machine, so no upper bound (a stall
  // that is never reported hangs join(): the test's timeout catches that).
  CHECK(ms >= 400);
}

TEST_CASE("pipeline: a driver error (EIO) fails the run with the reason, not retried, and the source is stopped") {
  ScriptedSource src(4, ScriptedSource::Then::kIoError);
  InvertProcessor proc;
  RecordingSink sink;
  Pipeline p(src, proc, sink, PipelineOptions{});
  p.start();
  const auto t0 = std::chrono::steady_clock::now();
  while (!p.finished() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const PipelineResult r = p.join();
  CHECK(r.failed);
  CHECK(r.source_error);
  CHECK(r.source_error_kind == SourceErrorKind::kIo);
  CHECK(r.error.find("Input/output error") != std::string::npos);
  CHECK(r.processed <= 4);
  CHECK(src.stops >= 1);
}

TEST_CASE("pipeline: a pause shorter than the stall timeout is recovered from: every later frame arrives") {
  ScriptedSource src(5, ScriptedSource::Then::kPause, 300);
  InvertProcessor proc;
  RecordingSink sink;
  PipelineOptions opt;
  opt.stall_timeout_ms = 5000;  // generous: the pause is 300 ms of the source's own clock
  Pipeline p(src, proc, sink, opt);
  p.start();
  const auto t0 = std::chrono::steady_clock::now();
  while (!p.finished() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const PipelineResult r = p.join();
  CHECK_MESSAGE(!r.failed, r.error);
  CHECK(r.processed == 10);  // a pulled source: nothing dropped, the stream went on after the pause
  REQUIRE(sink.numbers.size() == 10);
  for (size_t i = 0; i < sink.numbers.size(); ++i) CHECK(sink.numbers[i].first == i);
}

TEST_CASE("pipeline: a consumer slower than the camera: the latest frames win, drops are counted, the source keeps a buffer") {
  // The sink returns only after the camera delivered 4 more frames: slower by construction.
  constexpr int kFramesPerWrite = 4;
  constexpr uint64_t kWrites = 10;
  for (int depth : {1, 2}) {
    CAPTURE(depth);
    SourceRequest req;
    req.size = {320, 64};
    req.fps = 100;  // paced: a live source, frames come whether or not they are taken
    SyntheticSource camera(req);
    qiwarp_test::WatchedSource src(camera);
    qiwarp_test::PassThroughProcessor proc;
    qiwarp_test::SlowSink sink(src, kFramesPerWrite, depth);
    PipelineOptions opt;
    opt.max_frames = kWrites;
    opt.queue_depth = depth;
    Pipeline p(src, proc, sink, opt);
    p.start();
    // Depth 1: the queue's 3 slots hold views of the source's ring (3 holdable); depth 2 needs 4,
    // so frames are copied and each buffer goes back at once.
    const bool views = p.input_mode() == Pipeline::Input::kView;
    CHECK(views == (depth == 1));
    const auto t0 = std::chrono::steady_clock::now();
    while (!p.finished() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const PipelineResult r = p.join();
    CHECK_MESSAGE(!r.failed, r.error);
    CHECK(r.processed == kWrites);
    CHECK(sink.writes() == kWrites);
    CHECK(sink.camera_stalled() == 0);
    CHECK(sink.out_of_order() == 0);
    CHECK(sink.stale() == 0);  // never older than the queue depth allows
    // During each write at least kFramesPerWrite - 1 frames were queued and at most `depth` kept.
    CHECK(r.queue_dropped >= kWrites * uint64_t(kFramesPerWrite - 1 - depth));
    // Every captured frame was processed, dropped (counted) or left over at the stop: the pending
    // ones and the one the capture thread was committing when the stop came.
    REQUIRE(r.captured >= r.processed + r.queue_dropped);
    CHECK(r.captured - r.processed - r.queue_dropped <= uint64_t(depth) + 1);
    CHECK(src.max_out() == (views ? LatestFrameQueue::slots_for(depth) : 1));
    CHECK(src.max_out() <= camera.holdable_frames());  // a driver would always keep a buffer
    CHECK(src.out() == 0);                            // every frame went back
  }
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

namespace {
// Keeps a packed copy of every frame it gets.
class CopyingSink : public FrameSink {
 public:
  using FrameSink::open;
  using FrameSink::write;
  void open(const FrameFormat& f, double) override { format = f; }
  void write(const eng::ConstFrameView& frame, uint64_t) override {
    std::vector<uint8_t> bytes;
    for (int p = 0; p < eng::plane_count(frame.format); ++p) {
      const auto [row, rows] = plane_extent(frame.format, p, frame.width, frame.height);
      for (int y = 0; y < rows; ++y) {
        const uint8_t* r = frame.plane[p] + y * frame.stride[p];
        bytes.insert(bytes.end(), r, r + row);
      }
    }
    frames.push_back(std::move(bytes));
  }
  std::string describe() const override { return "copying"; }
  FrameFormat format;
  std::vector<std::vector<uint8_t>> frames;
};
}  // namespace

TEST_CASE("pipeline: every capture format reaches the engine as it is and leaves it byte for byte as the engine makes it") {
  const int w = 320, h = 240;
  const CoordMap_for_test map = rotation_map(w, h, -3.0);
  const rt_resample::KernelDef& k = *rt_resample::find_kernel("sacht-quadratic");
  const rt_resample::BorderSpec border{rt_resample::Border::kConstant, 0.0};
  for (PixelFormat pf : {PixelFormat::kRGB24, PixelFormat::kBGR24, PixelFormat::kYUYV, PixelFormat::kNV12,
                         PixelFormat::kI420, PixelFormat::kGREY, PixelFormat::kGREY16}) {
    for (int queue : {1, 3}) {  // 3: more slots than the source can hold, so frames are copied
      CAPTURE(pixel_format_name(pf));
      CAPTURE(queue);
      SourceRequest req;
      req.size = {w, h};
      req.format = pf;
      SyntheticSource src(req);
      EngineWarpProcessor proc(k, map.map, Size{w, h}, border);
      CopyingSink sink;
      PipelineOptions opt;
      opt.max_frames = 4;
      opt.queue_depth = queue;
      Pipeline p(src, proc, sink, opt);
      p.start();
      while (!p.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      const PipelineResult r = p.join();
      CHECK(!r.failed);
      CHECK(p.input_mode() == (queue == 1 ? Pipeline::Input::kView : Pipeline::Input::kCopy));
      const eng::PixelFormat ef = *engine_format(pf);
      CHECK(sink.format == FrameFormat{ef, w, h, YuvRange::kLimited});
      REQUIRE(sink.frames.size() == 4);
      // The engine called directly on the same frames.
      SyntheticSource again(req);
      again.start();
      eng::ResamplerOptions ro;
      ro.border = border;
      eng::Resampler direct(k, ef, w, h, map.map, ro);
      std::vector<uint8_t> want(eng::packed_frame_bytes(ef, w, h));
      for (size_t n = 0; n < 4; ++n) {
        Frame f;
        REQUIRE(again.acquire(f, 100) == AcquireStatus::kFrame);
        direct.process(FrameDecoder::view(f), eng::packed_frame(ef, w, h, want.data()));
        again.release(f);
        CHECK(sink.frames[n] == want);
      }
    }
  }
}

TEST_CASE("pipeline: a processor that takes only RGB gets the RGB path (the reference processor's)") {
  const int w = 320, h = 240;
  SourceRequest req;
  req.size = {w, h};
  req.format = PixelFormat::kNV12;
  SyntheticSource src(req);
  struct RgbOnly : InvertProcessor {
    bool accepts(eng::PixelFormat f) const override { return f == eng::PixelFormat::kRgb24 || f == eng::PixelFormat::kGray8; }
  } proc;
  CopyingSink sink;
  PipelineOptions opt;
  opt.max_frames = 2;
  Pipeline p(src, proc, sink, opt);
  p.start();
  while (!p.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  CHECK(!p.join().failed);
  CHECK(p.input_mode() == Pipeline::Input::kRgbDecode);
  CHECK(sink.format.format == eng::PixelFormat::kRgb24);
  // What FrameDecoder's RGB path makes of the same frame, inverted.
  SyntheticSource again(req);
  again.start();
  Frame f;
  REQUIRE(again.acquire(f, 100) == AcquireStatus::kFrame);
  FrameDecoder dec;
  dec.prepare(PixelFormat::kNV12, {w, h});
  rt_resample::Image<uint8_t> rgb(w, h, 3);
  dec.decode(f, rgb.view());
  std::vector<uint8_t> want(size_t(w) * h * 3);
  for (size_t i = 0; i < want.size(); ++i) want[i] = uint8_t(255 - rgb.view().data[i]);
  REQUIRE(!sink.frames.empty());
  CHECK(sink.frames[0] == want);
}

TEST_CASE("synthetic source: a held frame is never overwritten, however many frames pass meanwhile") {
  SourceRequest req;
  req.size = {320, 64};
  SyntheticSource src(req);
  src.start();
  Frame held;
  REQUIRE(src.acquire(held, 100) == AcquireStatus::kFrame);
  const std::vector<uint8_t> copy(held.plane[0], held.plane[0] + held.stride[0] * 64);
  Frame other;
  REQUIRE(src.acquire(other, 100) == AcquireStatus::kFrame);  // a second one held too
  for (int n = 0; n < 12; ++n) {
    Frame f;
    REQUIRE(src.acquire(f, 100) == AcquireStatus::kFrame);
    CHECK(f.plane[0] != held.plane[0]);
    CHECK(f.plane[0] != other.plane[0]);
    CHECK(read_synthetic_frame_number(f.plane[0] + 2 * f.stride[0], 320, 3) == int64_t(n + 2));
    src.release(f);
  }
  CHECK(std::vector<uint8_t>(held.plane[0], held.plane[0] + held.stride[0] * 64) == copy);
  CHECK(read_synthetic_frame_number(other.plane[0] + 2 * other.stride[0], 320, 3) == 1);
  src.release(held);
  src.release(other);
}
