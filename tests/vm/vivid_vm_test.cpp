// Runs inside the qemu guest the vm test boots (tests/vm/CMakeLists.txt, scripts/vm/): real V4L2
// capture from the vivid driver through the real pipeline, and the failure paths a real driver
// produces. Nothing of the kernel interface is mocked.
//
// Working directory /data holds vivid-640x480.yml (the calibration the pipeline undistorts with).
#include <doctest/doctest.h>

#include <linux/videodev2.h>
#include <pthread.h>
#include <sys/resource.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <thread>

#include "platform/frame_decoder.h"
#include "platform/pipeline.h"
#include "platform/v4l2_capture.h"
#include "platform/v4l2_device.h"
#include "platform/v4l2_output.h"
#include "platform/warp_processor.h"
#include "rt_resample/kernels.h"

using namespace platform;

namespace {

// The whole test runs at nice 10 (threads inherit it): vivid's frame generator, a kernel thread at
// nice 0 that plays the camera hardware, must never wait behind the busy processing thread, or it
// skips sequence numbers. The capture thread runs SCHED_FIFO regardless.
const int kNiced = setpriority(PRIO_PROCESS, 0, 10);

const char* kCalibration = "vivid-640x480.yml";
constexpr Size k640x480{640, 480};

// vivid's capture and output nodes. The guest loads two vivid instances, each with a capture and
// an output node: the first speaks the single-planar API, the second only the multi-planar one.
std::string vivid_node(bool capture, bool multiplanar = false) {
  for (const auto& path : find_v4l2_nodes(capture)) {
    V4L2Device d(path);
    if (d.driver() == "vivid" && d.multiplanar() == multiplanar) return path;
  }
  return {};
}

const rt_resample::KernelDef& kernel() {
  const rt_resample::KernelDef* k = rt_resample::default_kernel();
  REQUIRE(k);
  return *k;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Sets a vivid control by name on the capture node (its test controls live on every node).
void set_vivid_control(const std::string& node, const std::string& name, int64_t value) {
  V4L2Device d(node);
  const auto id = d.find_control(name);
  REQUIRE_MESSAGE(id.has_value(), "vivid has no control '" << name << "'");
  d.set_control(*id, value);
}

// Line-buffered stdout: the guest's output reaches the console log even if the test dies.
const int kLineBuffered = setvbuf(stdout, nullptr, _IOLBF, 0);

bool realtime = false;  // whether the last run_pipeline's capture thread ran SCHED_FIFO
Pipeline::Input last_input = Pipeline::Input::kCopy;  // how the last run_pipeline's frames reached the engine
FrameFormat last_working;

PipelineResult run_pipeline(FrameSource& src, FrameProcessor& proc, FrameSink& sink, PipelineOptions opt,
                            double limit_s, const std::function<void(Pipeline&)>& during = {}) {
  Pipeline p(src, proc, sink, opt);
  p.start();
  const auto t0 = std::chrono::steady_clock::now();
  bool acted = false;
  double next_report = 10;
  (void)kLineBuffered;
  while (!p.finished() && seconds_since(t0) < limit_s) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (seconds_since(t0) > next_report) {  // progress, for a run that does not finish in time
      std::printf("  %.0f s: %s\n", next_report, format_stats(p.take_window()).c_str());
      next_report += 10;
    }
    if (during && !acted && seconds_since(t0) > 1.0) {
      during(p);
      acted = true;
    }
  }
  const bool timed_out = !p.finished();
  realtime = p.capture_is_realtime();
  last_input = p.input_mode();
  last_working = p.working_format();
  p.request_stop();
  PipelineResult r = p.join();
  CHECK_MESSAGE(!timed_out, "the pipeline did not finish within " << limit_s << " s");
  return r;
}

class CountingSink : public FrameSink {
 public:
  using FrameSink::open;
  using FrameSink::write;
  void open(const FrameFormat& f, double) override { format = f; }
  void write(const rt_resample::engine::ConstFrameView&, uint64_t) override { ++frames; }
  std::string describe() const override { return "count"; }
  FrameFormat format;
  uint64_t frames = 0;
};

}  // namespace

TEST_CASE("vivid: devices are there and enumerate") {
  const std::string cap = vivid_node(true), out = vivid_node(false);
  REQUIRE_MESSAGE(!cap.empty(), describe_v4l2_devices());
  REQUIRE(!out.empty());
  std::printf("%s", describe_v4l2_devices().c_str());
  CHECK(kNiced == 0);
  V4L2Device d(cap);
  bool has_yuyv = false;
  for (const auto& f : d.enumerate_formats(V4L2_BUF_TYPE_VIDEO_CAPTURE)) has_yuyv |= f.fourcc == V4L2_PIX_FMT_YUYV;
  CHECK(has_yuyv);
}

TEST_CASE("vivid: 640x480 YUYV through the pipeline (undistortion) into vivid's output device") {
  const std::string cap = vivid_node(true), out = vivid_node(false);
  SourceRequest req;
  req.size = k640x480;
  req.format = PixelFormat::kYUYV;
  req.fps = 5;      // what vivid sustains at 640x480 under software emulation on a busy host
  req.buffers = 8;
  V4L2Capture src(cap, req);
  WarpProcessorOptions wopt;
  wopt.calibration = kCalibration;
  auto proc = make_warp_processor(kernel(), wopt);
  V4L2Output sink(out);
  PipelineOptions opt;
  // Under software emulation a 640x480 YUYV warp takes 3-7 s of the guest's time (measured; the
  // host's load decides): 8 frames keep the run near a minute.
  opt.max_frames = 8;
  opt.queue_depth = 2;
  // The guest has 2 CPUs: processing (the busy thread) on the second leaves the first to vivid's
  // frame generator thread and the capture thread. vivid numbers frames by wall time, so a
  // generator starved for a frame period skips sequence numbers.
  opt.processing_cpu = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const PipelineResult r = run_pipeline(src, *proc, sink, opt, 120);
  const double s = seconds_since(t0);
  std::printf("vivid pipeline: %s; %s\n  %llu frames captured, %llu processed, %llu queue drops, %llu sequence gaps in %.2f s: %s\n",
              src.describe().c_str(), proc->describe().c_str(), (unsigned long long)r.captured,
              (unsigned long long)r.processed, (unsigned long long)r.queue_dropped,
              (unsigned long long)r.sequence_gaps, s, format_stats(r.total).c_str());
  CHECK_MESSAGE(!r.failed, r.error);
  std::printf("capture thread SCHED_FIFO: %s; per frame on the processing thread: decode %.2f ms, warp %.2f ms, sink %.2f ms\n",
              realtime ? "yes" : "no", r.decode_ms, r.process_ms, r.sink_ms);
  CHECK(src.format() == PixelFormat::kYUYV);
  CHECK(src.size() == k640x480);
  // The driver's mmap buffers go to the engine as they are (no decode, no copy), the frames warped
  // in YUYV and written to vivid's output in YUYV.
  std::printf("frames: warped as %s (%s); sink %s\n", to_string(last_working).c_str(), Pipeline::input_name(last_input),
              sink.describe().c_str());
  CHECK(last_input == Pipeline::Input::kView);
  CHECK(last_working.format == rt_resample::engine::PixelFormat::kYuyv);
  CHECK(sink.device_format() == PixelFormat::kYUYV);
  CHECK(r.decode_ms < r.process_ms);
  CHECK(r.processed == 8);
  CHECK(sink.frames_written() == 8);
  CHECK(r.captured >= 8);
  CHECK(r.sequence_gaps == 0);  // the driver's sequence numbers are contiguous
  // Capture sustains vivid's rate: at least 90 % of the requested rate over the run (processing is
  // slower under emulation: the queue drops frames, latest wins, but the driver loses none).
  // Measured on the driver's timestamps over the whole run, sequence numbers first to last.
  const double capture_fps = r.source_fps();
  std::printf("vivid capture rate: %.2f fps over sequences %llu..%llu (requested %.1f, device says %.1f)\n",
              capture_fps, (unsigned long long)r.first_sequence, (unsigned long long)r.last_sequence, req.fps,
              src.fps());
  CHECK(src.fps() == doctest::Approx(req.fps).epsilon(0.01));
  CHECK(r.last_sequence - r.first_sequence + 1 == r.captured);  // every frame of the range arrived
  CHECK(capture_fps == doctest::Approx(req.fps).epsilon(0.05));
}

TEST_CASE("vivid: a captured YUYV frame rectified by the pipeline matches the offline reference") {
  const std::string cap = vivid_node(true);
  SourceRequest req;
  req.size = k640x480;
  req.format = PixelFormat::kYUYV;
  V4L2Capture src(cap, req);
  src.start();
  Frame f;
  const auto t0 = std::chrono::steady_clock::now();
  AcquireStatus st = AcquireStatus::kTimeout;
  for (int i = 0; i < 5;) {  // skip the first frames, take the fifth
    st = src.acquire(f, 2000);
    REQUIRE(seconds_since(t0) < 10);
    if (st != AcquireStatus::kFrame) continue;
    if (++i < 5) src.release(f);
  }
  // The same pixel-format path the pipeline takes: YUYV -> RGB (FrameDecoder), then warp.
  std::vector<uint8_t> yuyv(f.plane[0], f.plane[0] + f.stride[0] * size_t(f.height));
  const size_t stride = f.stride[0];
  src.release(f);
  src.stop();
  Frame saved = f;
  saved.plane[0] = yuyv.data();
  saved.stride[0] = stride;
  FrameDecoder dec;
  dec.prepare(PixelFormat::kYUYV, k640x480);
  rt_resample::Image<uint8_t> rgb(640, 480, 3);
  dec.decode(saved, rgb.view());

  // The frame is not flat (vivid's colour bars and text), so the comparison means something.
  int lo = 255, hi = 0;
  for (uint8_t v : rgb.samples()) lo = std::min<int>(lo, v), hi = std::max<int>(hi, v);
  CHECK(hi - lo > 100);

  // The pipeline's processor (the real-time engine) against rt_resample's double reference path on
  // the same decoded frame. The engine samples positions rounded to 1/256 pixel
  // (rt_resample/engine/static_map.h): the reference evaluated at those positions is what it must
  // reproduce, to 1 LSB. At the exact positions (what rt-warp computes offline) the rounding shows
  // at steep edges, and for a discontinuous phi (sacht-quadratic jumps by 0.04 at +-1/2) where a
  // position lies within 1/512 px of a jump: measured, reported, bounded to under 1 % of samples.
  auto differences = [](const rt_resample::Image<uint8_t>& a, const rt_resample::Image<uint8_t>& b, int* worst,
                        long* beyond) {
    *worst = 0;
    *beyond = 0;
    for (size_t i = 0; i < a.samples().size(); ++i) {
      const int d = std::abs(int(a.samples()[i]) - int(b.samples()[i]));
      *worst = std::max(*worst, d);
      *beyond += d > 1;
    }
  };
  for (const char* name : {"", "omoms3"}) {
    const rt_resample::KernelDef* k = *name ? rt_resample::find_kernel(name) : &kernel();
    REQUIRE(k);
    CAPTURE(k->name);
    WarpProcessorOptions wopt;
    wopt.calibration = kCalibration;
    auto live = make_warp_processor(*k, wopt);  // what rt-camera runs
    const ImageFormat lf = live->prepare({640, 480, 3});
    rt_resample::Image<uint8_t> a(lf.width, lf.height, 3), exact(lf.width, lf.height, 3), at(lf.width, lf.height, 3);
    live->process(rgb.view(), a.view());
    ReferenceWarpProcessor offline(*k, wopt);  // rt_resample's double reference (rt-warp)
    REQUIRE(offline.prepare({640, 480, 3}) == lf);
    offline.process(rgb.view(), exact.view());
    int worst_exact = 0, worst_at = 0;
    long beyond_exact = 0, beyond_at = 0;
    differences(a, exact, &worst_exact, &beyond_exact);
    if (auto* engine = dynamic_cast<EngineWarpProcessor*>(live.get())) {
      ReferenceWarpProcessor sampled(*k, engine->sampled_positions(), k640x480, wopt.border);
      REQUIRE(sampled.prepare({640, 480, 3}) == lf);
      sampled.process(rgb.view(), at.view());
      differences(a, at, &worst_at, &beyond_at);
    }
    std::printf("offline check %s: %s\n  vs reference at the engine's positions: max %d LSB; at exact positions (rt-warp): "
                "max %d LSB, %ld of %zu samples beyond 1 LSB\n",
                k->name, live->describe().c_str(), worst_at, worst_exact, beyond_exact, a.samples().size());
    CHECK(worst_at <= 1);
    CHECK(double(beyond_exact) / double(a.samples().size()) < 0.01);
  }
}

TEST_CASE("vivid: YUYV, NV12 and I420 frames decode to vivid's own RGB24 rendering") {
  for (bool multiplanar : {false, true}) {
  CAPTURE(multiplanar);
  const std::string cap = vivid_node(true, multiplanar);
  REQUIRE(!cap.empty());
  auto grab = [&](PixelFormat pf, rt_resample::Image<uint8_t>& out) {
    SourceRequest req;
    req.size = k640x480;
    req.format = pf;
    V4L2Capture c(cap, req);
    c.start();
    REQUIRE(c.format() == pf);
    Frame f;
    const auto t0 = std::chrono::steady_clock::now();
    while (c.acquire(f, 1000) != AcquireStatus::kFrame) REQUIRE(seconds_since(t0) < 10);
    FrameDecoder dec;
    dec.prepare(pf, c.size());
    out = rt_resample::Image<uint8_t>(c.size().width, c.size().height, working_channels(pf));
    dec.decode(f, out.view());
    c.release(f);
    std::printf("decoded %s: %s, stride %zu\n", pixel_format_name(pf), c.describe().c_str(), f.stride[0]);
  };
  rt_resample::Image<uint8_t> rgb, grey;
  grab(PixelFormat::kRGB24, rgb);
  grab(PixelFormat::kGREY, grey);
  CHECK(grey.channels() == 1);
  {  // vivid's GREY is the full-range Rec. 709 luma of its RGB rendering (measured: white 191 ->
     // 190, yellow -> 176, blue -> 13); a wrong stride or plane would be far off.
    double sum = 0;
    long n = 0;
    for (int y = 160; y < 440; ++y)
      for (int x = 0; x < 640; ++x) {
        const auto p = [&](int c) { return double(rgb.view().at(x, y, c)); };
        sum += std::fabs(grey.view().at(x, y) - (0.2126 * p(0) + 0.7152 * p(1) + 0.0722 * p(2)));
        ++n;
      }
    std::printf("grey vs Rec. 709 luma of vivid's RGB24: mean difference %.2f\n", sum / double(n));
    CHECK(sum / double(n) < 1.5);
  }
  for (PixelFormat pf : {PixelFormat::kYUYV, PixelFormat::kNV12, PixelFormat::kI420}) {
    CAPTURE(pixel_format_name(pf));
    rt_resample::Image<uint8_t> img;
    grab(pf, img);
    // Rows below vivid's text overlay; columns 3 px away from each bar edge (chroma is subsampled).
    long n = 0, close = 0;
    int worst = 0;
    for (int y = 160; y < 440; ++y)
      for (int x = 4; x < 636; ++x) {
        bool edge = false;
        for (int d = -3; d <= 3 && !edge; ++d)
          for (int c = 0; c < 3; ++c) edge |= rgb.view().at(x + d, y, c) != rgb.view().at(x, y, c);
        if (edge) continue;
        for (int c = 0; c < 3; ++c) {
          const int diff = std::abs(img.view().at(x, y, c) - rgb.view().at(x, y, c));
          worst = std::max(worst, diff);
          close += diff <= 3;
          ++n;
        }
      }
    std::printf("%s vs vivid's RGB24: %ld samples compared, %.2f %% within 3 LSB, max %d\n", pixel_format_name(pf), n,
                100.0 * close / std::max(n, 1L), worst);
    CHECK(n > 100000);
    CHECK(double(close) / double(n) > 0.99);
  }
  }
}

TEST_CASE("vivid: a multi-planar-API device streams through the pipeline") {
  const std::string cap = vivid_node(true, true);
  REQUIRE(!cap.empty());
  SourceRequest req;
  req.size = k640x480;
  req.format = PixelFormat::kNV12;
  req.fps = 5;
  V4L2Capture src(cap, req);
  WarpProcessorOptions wopt;
  wopt.calibration = kCalibration;
  auto proc = make_warp_processor(kernel(), wopt);
  CountingSink sink;
  PipelineOptions opt;
  opt.max_frames = 5;
  const PipelineResult r = run_pipeline(src, *proc, sink, opt, 90);
  std::printf("multi-planar: %s: %llu frames, %llu sequence gaps\n", src.describe().c_str(),
              (unsigned long long)sink.frames, (unsigned long long)r.sequence_gaps);
  CHECK_MESSAGE(!r.failed, r.error);
  CHECK(src.describe().find("multi-planar") != std::string::npos);
  CHECK(last_input == Pipeline::Input::kView);
  CHECK(sink.format.format == rt_resample::engine::PixelFormat::kNv12);
  CHECK(sink.frames == 5);
  CHECK(r.sequence_gaps == 0);
}

TEST_CASE("vivid: failures a real driver produces are reported, never a hang") {
  const std::string cap = vivid_node(true);
  SourceRequest req;
  req.size = k640x480;
  req.format = PixelFormat::kYUYV;

  SUBCASE("no such device") {
    V4L2Capture none("/dev/video63", req);
    CHECK_THROWS_AS(none.start(), SourceError);
    try {
      none.start();
    } catch (const SourceError& e) {
      CHECK(e.kind() == SourceErrorKind::kNoDevice);
      std::printf("no such device: %s\n", e.what());
    }
  }
  SUBCASE("device busy: a second stream on the same node") {
    V4L2Capture first(cap, req);
    first.start();
    V4L2Capture second(cap, req);
    try {
      second.start();
      FAIL("a second capture started on a busy device");
    } catch (const SourceError& e) {
      std::printf("busy: %s\n", e.what());
      CHECK(e.kind() == SourceErrorKind::kBusy);
    }
    first.stop();
    V4L2Capture third(cap, req);  // stopping returned the buffers: the node is free again
    CHECK_NOTHROW(third.start());
  }
  SUBCASE("unsupported format and size: the nearest is negotiated and said") {
    SourceRequest odd = req;
    odd.format = PixelFormat::kMJPEG;  // vivid has no compressed formats
    odd.size = {643, 479};
    V4L2Capture c(cap, odd);
    c.start();
    std::printf("negotiated: %s; notes: %s\n", c.describe().c_str(), c.notes().c_str());
    CHECK(c.format() != PixelFormat::kMJPEG);
    CHECK(c.notes().find("mjpeg") != std::string::npos);
    CHECK(c.notes().find("643x479") != std::string::npos);
    Frame f;
    AcquireStatus st;
    const auto t0 = std::chrono::steady_clock::now();
    while ((st = c.acquire(f, 500)) != AcquireStatus::kFrame && seconds_since(t0) < 10) {
    }
    CHECK(st == AcquireStatus::kFrame);
  }
  SUBCASE("calibration size differs from the stream size") {
    SourceRequest small = req;
    small.size = {320, 240};
    V4L2Capture c(cap, small);
    WarpProcessorOptions wopt;
    wopt.calibration = kCalibration;
    auto proc = make_warp_processor(kernel(), wopt);
    CountingSink sink;
    Pipeline p(c, *proc, sink, PipelineOptions{});
    try {
      p.start();
      FAIL("a 640x480 calibration was used on a 320x240 stream");
    } catch (const std::invalid_argument& e) {
      std::printf("calibration size: %s\n", e.what());
      CHECK(std::string(e.what()).find("is for 640x480 images but the stream is " + to_string(c.size())) != std::string::npos);
    }
    V4L2Capture again(cap, req);  // the failed start stopped the stream and closed the node
    CHECK_NOTHROW(again.start());
  }
  SUBCASE("VIDIOC_STREAMON error injected") {
    set_vivid_control(cap, "Inject VIDIOC_STREAMON Error", 1);
    V4L2Capture c(cap, req);
    try {
      c.start();
      FAIL("STREAMON did not fail");
    } catch (const SourceError& e) {
      std::printf("streamon: %s\n", e.what());
      CHECK(std::string(e.what()).find("VIDIOC_STREAMON") != std::string::npos);
    }
    V4L2Capture again(cap, req);
    CHECK_NOTHROW(again.start());
  }
  SUBCASE("EINTR: signals hitting the capture thread") {
    static std::atomic<int> hits{0};
    struct sigaction sa {};
    sa.sa_handler = [](int) { ++hits; };
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: poll/ioctl really return EINTR
    sigaction(SIGUSR1, &sa, nullptr);
    V4L2Capture c(cap, req);
    c.start();
    std::atomic<bool> done{false};
    const pthread_t me = pthread_self();
    std::thread storm([&] {
      while (!done) {
        pthread_kill(me, SIGUSR1);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
    uint64_t frames = 0, last = 0, gaps = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (frames < 30 && seconds_since(t0) < 20) {
      Frame f;
      if (c.acquire(f, 1000) != AcquireStatus::kFrame) continue;
      if (frames && f.sequence != last + 1) gaps += f.sequence - last - 1;
      last = f.sequence;
      ++frames;
      c.release(f);
    }
    done = true;
    storm.join();
    std::printf("EINTR: %llu frames, %d signals, %llu sequence gaps\n", (unsigned long long)frames, hits.load(),
                (unsigned long long)gaps);
    CHECK(frames == 30);  // every interrupted poll/ioctl was retried: no error, no lost buffer
    CHECK(hits.load() > 100);
    signal(SIGUSR1, SIG_IGN);
  }
  SUBCASE("stuck device: every buffer dropped -> timeout error") {
    set_vivid_control(cap, "Percentage of Dropped Buffers", 100);
    V4L2Capture c(cap, req);
    WarpProcessorOptions wopt;
    wopt.calibration = kCalibration;
    auto proc = make_warp_processor(kernel(), wopt);
    CountingSink sink;
    PipelineOptions opt;
    opt.stall_timeout_ms = 1500;
    const auto t0 = std::chrono::steady_clock::now();
    const PipelineResult r = run_pipeline(c, *proc, sink, opt, 20);
    const double s = seconds_since(t0);
    set_vivid_control(cap, "Percentage of Dropped Buffers", 0);
    std::printf("stuck: after %.2f s: %s\n", s, r.error.c_str());
    CHECK(r.failed);
    CHECK(r.source_error_kind == SourceErrorKind::kStuck);
    CHECK(s < 6);
  }
}

// Last: vivid's disconnect removes the nodes for good.
TEST_CASE("vivid: the device vanishing mid-stream (ENODEV) ends the run with that reason") {
  const std::string cap = vivid_node(true);
  SourceRequest req;
  req.size = k640x480;
  req.format = PixelFormat::kYUYV;
  V4L2Capture src(cap, req);
  WarpProcessorOptions wopt;
  wopt.calibration = kCalibration;
  auto proc = make_warp_processor(kernel(), wopt);
  CountingSink sink;
  const auto t0 = std::chrono::steady_clock::now();
  const PipelineResult r = run_pipeline(src, *proc, sink, PipelineOptions{}, 30, [&](Pipeline&) {
    set_vivid_control(cap, "Disconnect", 1);
  });
  std::printf("disconnect: after %.2f s, %llu frames: %s\n", seconds_since(t0), (unsigned long long)sink.frames,
              r.error.c_str());
  CHECK(sink.frames > 0);
  CHECK(r.failed);
  CHECK(r.source_error_kind == SourceErrorKind::kVanished);
  CHECK(seconds_since(t0) < 10);
}
