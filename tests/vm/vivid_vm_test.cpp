// Runs inside the qemu guest the vm test boots (tests/vm/CMakeLists.txt, scripts/vm/): real V4L2
// capture from the vivid driver through the real pipeline, and the failure paths a real driver
// produces. Nothing of the kernel interface is mocked.
//
// Working directory /data holds vivid-640x480.yml (the calibration the pipeline undistorts with)
// and rt-camera, which the fault cases run as a user would (its exit status and messages).
#include <doctest/doctest.h>

#include <dirent.h>
#include <fcntl.h>
#include <linux/videodev2.h>
#include <pthread.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "platform/frame_decoder.h"
#include "platform/pipeline.h"
#include "platform/v4l2_capture.h"
#include "platform/v4l2_device.h"
#include "platform/v4l2_output.h"
#include "platform/warp_processor.h"
#include "rt_resample/kernels.h"
#include "../platform/slow_consumer.h"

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

// Sets a vivid control for the scope (e.g. 100 % dropped buffers), back to `after` at its end, also
// when a check fails.
class ScopedVividControl {
 public:
  ScopedVividControl(std::string node, std::string name, int64_t value, int64_t after)
      : node_(std::move(node)), name_(std::move(name)), after_(after) {
    set_vivid_control(node_, name_, value);
  }
  ~ScopedVividControl() {
    try {
      set_vivid_control(node_, name_, after_);
    } catch (...) {
    }
  }

 private:
  std::string node_, name_;
  int64_t after_;
};

// vivid's name of the control that makes the next buffer come back flagged V4L2_BUF_FLAG_ERROR
// (renamed from "Inject VIDIOC_DQBUF Error" in later kernels; the guest's kernel says which).
std::string buffer_error_control(const std::string& node) {
  for (const char* name : {"Inject V4L2_BUF_FLAG_ERROR", "Inject VIDIOC_DQBUF Error"})
    if (V4L2Device(node).find_control(name)) return name;
  return {};
}

// What this process holds of the kernel's resources: every fd, the V4L2 nodes and DMABUFs among
// them, and the mappings of a V4L2 node (the mmap'ed driver buffers). A run that ends, however it
// ends, must give all of it back.
struct Resources {
  int fds = 0, device_fds = 0, dmabuf_fds = 0, device_maps = 0;
  bool operator==(const Resources& o) const {
    return fds == o.fds && device_fds == o.device_fds && dmabuf_fds == o.dmabuf_fds && device_maps == o.device_maps;
  }
};
doctest::String toString(const Resources& r) {
  char b[128];
  std::snprintf(b, sizeof b, "%d fds (%d /dev/video, %d dmabuf), %d /dev/video mappings", r.fds, r.device_fds,
                r.dmabuf_fds, r.device_maps);
  return b;
}
Resources resources() {
  Resources r;
  DIR* d = opendir("/proc/self/fd");
  REQUIRE(d);
  while (const dirent* e = readdir(d)) {
    if (e->d_name[0] == '.' || std::atoi(e->d_name) == dirfd(d)) continue;
    char target[256] = {};
    const ssize_t n = readlink((std::string("/proc/self/fd/") + e->d_name).c_str(), target, sizeof target - 1);
    if (n < 0) continue;
    ++r.fds;
    r.device_fds += std::strncmp(target, "/dev/video", 10) == 0;
    r.dmabuf_fds += std::strstr(target, "dmabuf") != nullptr;
  }
  closedir(d);
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) r.device_maps += line.find(" /dev/video") != std::string::npos;
  return r;
}

// rt-camera run as a user runs it (posix_spawn, no shell), its stdout and stderr in one log. `act`
// is called once, as soon as `ready` says so of the log so far; the run is killed after limit_s
// (a hang: the case fails).
struct ToolRun {
  int status = -1;  // the exit status, 128 + signal when killed
  bool timed_out = false;
  double seconds = 0;
  std::string log;
};
std::string read_file(const char* path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
ToolRun run_rt_camera(const std::vector<std::string>& args, double limit_s,
                      const std::function<bool(const std::string&)>& ready = {},
                      const std::function<void()>& act = {}) {
  const char* log_path = "/tmp/rt-camera.log";
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  std::vector<std::string> all{"./rt-camera"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  // No LTTng session daemon in the guest: libcamera's tracing library must not wait for one.
  char env0[] = "LD_LIBRARY_PATH=/lib/qiwarp", env1[] = "HOME=/tmp", env2[] = "LTTNG_UST_REGISTER_TIMEOUT=0";
  char* envp[] = {env0, env1, env2, nullptr};
  pid_t pid = -1;
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = posix_spawn(&pid, "./rt-camera", &files, nullptr, argv.data(), envp);
  posix_spawn_file_actions_destroy(&files);
  REQUIRE_MESSAGE(rc == 0, "posix_spawn ./rt-camera: " << std::strerror(rc));
  ToolRun run;
  bool acted = false;
  int st = 0;
  while (true) {
    const pid_t w = waitpid(pid, &st, WNOHANG);
    if (w == pid) break;
    if (seconds_since(t0) > limit_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
      run.timed_out = true;
      break;
    }
    if (ready && !acted && ready(read_file(log_path))) {
      act();
      acted = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  run.seconds = seconds_since(t0);
  run.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  run.log = read_file(log_path);
  std::printf("rt-camera %s: exit %d after %.2f s%s\n", all.size() > 2 ? all[2].c_str() : "", run.status, run.seconds,
              run.timed_out ? " (killed: timeout)" : "");
  std::istringstream lines(run.log);
  for (std::string line; std::getline(lines, line);) std::printf("  | %s\n", line.c_str());
  return run;
}

// The fault cases stream 320x180 YUYV at 15 fps: cheap frames (a warp of one takes about a second
// under software emulation), so the cases cost little and do not depend on the warp's speed.
SourceRequest small_yuyv() {
  SourceRequest req;
  req.size = {320, 180};
  req.format = PixelFormat::kYUYV;
  req.fps = 15;
  return req;
}

// rt-camera's arguments for vivid's capture node, as small_yuyv(), --timeout MS.
std::vector<std::string> rt_camera_args(const std::string& node, int timeout_ms) {
  return {"--source", "v4l2:" + node, "--size", "320x180", "--format", "yuyv", "--fps", "15", "--warp", "rotate:2",
          "--kernel", "sacht-linear", "--sink", "null", "--timeout", std::to_string(timeout_ms)};
}

// After a run that ended, however: the node opens and streams again. For vivid after a disconnect
// this also proves the run let go of everything (vivid reconnects only once the last file handle
// of the device is closed, and every mapping of a buffer keeps its file open).
void streams_again(const std::string& node) {
  V4L2Capture c(node, small_yuyv());
  REQUIRE_NOTHROW(c.start());
  Frame f;
  const auto t0 = std::chrono::steady_clock::now();
  AcquireStatus st = AcquireStatus::kTimeout;
  while ((st = c.acquire(f, 500)) != AcquireStatus::kFrame && seconds_since(t0) < 20) {
  }
  CHECK(st == AcquireStatus::kFrame);
  if (st == AcquireStatus::kFrame) c.release(f);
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
  // The fault injection this kernel's vivid offers (VIDIOC_QUERYCTRL), which the fault cases use.
  std::string names;
  for (const auto& n : d.control_names()) names += (names.empty() ? "" : ", ") + n;
  std::printf("vivid controls: %s\n", names.c_str());
  for (const char* needed : {"Disconnect", "Percentage of Dropped Buffers", "Inject Fatal Streaming Error",
                             "Inject VIDIOC_STREAMON Error"})
    CHECK_MESSAGE(d.find_control(needed).has_value(), needed);
  CHECK(!buffer_error_control(cap).empty());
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
  qiwarp_test::WatchedSource watched(src);  // counts the driver's buffers the pipeline holds
  const auto t0 = std::chrono::steady_clock::now();
  const PipelineResult r = run_pipeline(watched, *proc, sink, opt, 120);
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
  // (No timing check that decoding was skipped: last_input == kView above says it deterministically;
  // decode_ms < process_ms said it through two wall-clock means of a loaded emulated guest.)
  CHECK(r.processed == 8);
  CHECK(sink.frames_written() == 8);
  CHECK(r.captured >= 8);
  // The driver never runs out of buffers: the pipeline holds at most its queue's slots of the 8
  // (processing is slower under emulation: the queue drops frames, latest wins). Gaps in vivid's
  // sequence numbers are reported, not asserted: its generator thread, starved by a loaded host,
  // skips numbers too (measured: 0 to 4 gaps at a load average of 3 to 13 on 2 cores).
  CHECK(watched.max_out() <= LatestFrameQueue::slots_for(opt.queue_depth));
  CHECK(watched.max_out() < req.buffers);
  CHECK(watched.out() == 0);
  // The rate on the driver's timestamps over the whole run, sequence numbers first to last.
  const double capture_fps = r.source_fps();
  std::printf("vivid capture rate: %.2f fps over sequences %llu..%llu (requested %.1f, device says %.1f)\n",
              capture_fps, (unsigned long long)r.first_sequence, (unsigned long long)r.last_sequence, req.fps,
              src.fps());
  CHECK(src.fps() == doctest::Approx(req.fps).epsilon(0.01));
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
  qiwarp_test::WatchedSource watched(src);
  const PipelineResult r = run_pipeline(watched, *proc, sink, opt, 90);
  std::printf("multi-planar: %s: %llu frames, %llu sequence gaps, at most %d buffers held\n", src.describe().c_str(),
              (unsigned long long)sink.frames, (unsigned long long)r.sequence_gaps, watched.max_out());
  CHECK_MESSAGE(!r.failed, r.error);
  CHECK(src.describe().find("multi-planar") != std::string::npos);
  CHECK(last_input == Pipeline::Input::kView);
  CHECK(sink.format.format == rt_resample::engine::PixelFormat::kNv12);
  CHECK(sink.frames == 5);
  CHECK(watched.max_out() < req.buffers);  // the driver always kept a buffer to fill (gaps: see above)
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
  SUBCASE("stuck device: every buffer dropped -> timeout error, nothing leaked") {
    const Resources before = resources();
    {
      ScopedVividControl drop(cap, "Percentage of Dropped Buffers", 100, 0);
      V4L2Capture c(cap, req);
      qiwarp_test::PassThroughProcessor proc;
      CountingSink sink;
      PipelineOptions opt;
      opt.stall_timeout_ms = 1500;
      const auto t0 = std::chrono::steady_clock::now();
      Resources during;
      const PipelineResult r = run_pipeline(c, proc, sink, opt, 20, [&](Pipeline&) { during = resources(); });
      const double s = seconds_since(t0);
      std::printf("stuck: after %.2f s: %s\n  while streaming: %s\n", s, r.error.c_str(), toString(during).c_str());
      CHECK(r.failed);
      CHECK(r.source_error_kind == SourceErrorKind::kStuck);
      CHECK(r.error.find("no frame from the source for") != std::string::npos);
      CHECK(sink.frames == 0);
      CHECK(during.device_maps == 4);  // the check sees the buffers while they are there
      CHECK(s < 20);                   // a hang would be caught by run_pipeline's bound
    }
    CHECK(resources() == before);
    streams_again(cap);  // the dropping is over: frames come again
  }
  SUBCASE("stuck device, rt-camera: --timeout ends it with exit 1 and the reason") {
    ScopedVividControl drop(cap, "Percentage of Dropped Buffers", 100, 0);
    const ToolRun run = run_rt_camera(rt_camera_args(cap, 1500), 60);
    CHECK(!run.timed_out);
    CHECK(run.status == 1);
    CHECK(run.log.find("rt-camera: error: no frame from the source for") != std::string::npos);
    CHECK(run.log.find("the device is stuck (timeout 1500 ms)") != std::string::npos);
  }
  SUBCASE("a buffer flagged V4L2_BUF_FLAG_ERROR is skipped and the stream goes on (recovery)") {
    V4L2Capture c(cap, small_yuyv());
    qiwarp_test::PassThroughProcessor proc;
    CountingSink sink;
    PipelineOptions opt;
    // 2 s of vivid's frames at its own pace: the error comes after 1 s, mid-run, however slow
    // the guest is (vivid never delivers faster than the rate asked for).
    opt.max_frames = 30;
    const std::string control = buffer_error_control(cap);
    REQUIRE(!control.empty());
    const PipelineResult r = run_pipeline(c, proc, sink, opt, 60, [&](Pipeline&) { set_vivid_control(cap, control, 1); });
    std::printf("buffer error: %llu frames, %llu skipped by the capture, %llu sequence gaps: %s\n",
                (unsigned long long)sink.frames, (unsigned long long)c.skipped_frames(),
                (unsigned long long)r.sequence_gaps, r.failed ? r.error.c_str() : "no error");
    CHECK_MESSAGE(!r.failed, r.error);
    CHECK(r.processed == 30);
    CHECK(c.skipped_frames() == 1);  // the flagged buffer, and only it
    CHECK(r.sequence_gaps >= 1);     // its sequence number is missing from the delivered ones
  }
  SUBCASE("a fatal streaming error (EIO) ends the run with the reason, nothing leaked") {
    const Resources before = resources();
    {
      V4L2Capture c(cap, req);
      qiwarp_test::PassThroughProcessor proc;
      CountingSink sink;
      const auto t0 = std::chrono::steady_clock::now();
      const PipelineResult r = run_pipeline(c, proc, sink, PipelineOptions{}, 30, [&](Pipeline&) {
        set_vivid_control(cap, "Inject Fatal Streaming Error", 1);
      });
      std::printf("fatal streaming error: after %.2f s, %llu frames: %s\n", seconds_since(t0),
                  (unsigned long long)sink.frames, r.error.c_str());
      CHECK(r.failed);
      CHECK(r.source_error_kind == SourceErrorKind::kIo);
      CHECK(r.error.find("Input/output error") != std::string::npos);
      CHECK(sink.frames > 0);
    }
    CHECK(resources() == before);
    streams_again(cap);  // a new stream starts without the error
  }
}

TEST_CASE("vivid: a consumer slower than the camera: latest frame wins, drops counted, the driver keeps a buffer") {
  const std::string cap = vivid_node(true);
  SourceRequest req = small_yuyv();
  req.buffers = 4;
  const Resources before = resources();
  constexpr int kFramesPerWrite = 4;  // the sink takes each frame only after 4 more were captured
  constexpr uint64_t kWrites = 8;
  {
    V4L2Capture camera(cap, req);
    qiwarp_test::WatchedSource src(camera);
    qiwarp_test::PassThroughProcessor proc;
    qiwarp_test::SlowSink sink(src, kFramesPerWrite, 1);
    PipelineOptions opt;
    opt.max_frames = kWrites;
    opt.queue_depth = 1;
    const PipelineResult r = run_pipeline(src, proc, sink, opt, 90);
    std::printf("slow consumer: %s; %llu written, %llu captured, %llu queue drops, %llu sequence gaps, at most %d of %d "
                "buffers held; latency %s\n",
                camera.describe().c_str(), (unsigned long long)sink.writes(), (unsigned long long)r.captured,
                (unsigned long long)r.queue_dropped, (unsigned long long)r.sequence_gaps, src.max_out(),
                camera.holdable_frames() + 1, format_stats(r.total).c_str());
    CHECK_MESSAGE(!r.failed, r.error);  // no stall: the driver never ran out of buffers to fill
    CHECK(last_input == Pipeline::Input::kView);
    CHECK(r.processed == kWrites);
    CHECK(sink.camera_stalled() == 0);
    CHECK(sink.out_of_order() == 0);
    CHECK(sink.stale() == 0);  // each frame taken was among the newest: latency bounded by the queue
    CHECK(r.queue_dropped >= kWrites * uint64_t(kFramesPerWrite - 2));
    REQUIRE(r.captured >= r.processed + r.queue_dropped);
    CHECK(r.captured - r.processed - r.queue_dropped <= 2);
    CHECK(src.max_out() == LatestFrameQueue::slots_for(1));
    CHECK(src.max_out() < 4);  // one of the 4 buffers always stays queued in the driver
    CHECK(src.out() == 0);
  }
  CHECK(resources() == before);
}

// vivid's Disconnect (a USB camera unplugged): every ioctl of the open file handles fails with
// ENODEV; vivid reconnects once the last handle of the device is closed.
TEST_CASE("vivid: the device vanishing mid-stream (ENODEV) ends the run with that reason, nothing leaked") {
  const std::string cap = vivid_node(true);
  const Resources before = resources();
  Resources during;
  {
    V4L2Capture src(cap, small_yuyv());
    // Processing costs nothing here: the run ends as soon as the capture thread meets the
    // disconnect (a frame being processed would be finished first; rt-camera's case below warps).
    qiwarp_test::PassThroughProcessor proc;
    CountingSink sink;
    const auto t0 = std::chrono::steady_clock::now();
    const PipelineResult r = run_pipeline(src, proc, sink, PipelineOptions{}, 30, [&](Pipeline&) {
      during = resources();
      set_vivid_control(cap, "Disconnect", 1);
    });
    std::printf("disconnect: after %.2f s, %llu frames: %s\n  before: %s; while streaming: %s; after: %s\n",
                seconds_since(t0), (unsigned long long)sink.frames, r.error.c_str(), toString(before).c_str(),
                toString(during).c_str(), toString(resources()).c_str());
    CHECK(sink.frames > 0);
    CHECK(r.failed);
    CHECK(r.source_error_kind == SourceErrorKind::kVanished);
    CHECK(r.error.find("No such device (the device went away)") != std::string::npos);
    CHECK(seconds_since(t0) < 30);
  }
  // While streaming: the node, its 4 mmap'ed buffers and their DMABUF fds; afterwards none of it.
  CHECK(during.device_fds == before.device_fds + 1);
  CHECK(during.device_maps == before.device_maps + 4);
  CHECK(during.dmabuf_fds == before.dmabuf_fds + 4);
  CHECK(resources() == before);
  streams_again(cap);  // vivid reconnected: the stream let go of every handle and mapping
}

TEST_CASE("vivid: rt-camera when the camera is unplugged mid-stream: exit 1, the reason said") {
  const std::string cap = vivid_node(true);
  // Unplugged once frames flow: after rt-camera's first once-a-second line with frames in it.
  auto streaming = [](const std::string& log) {
    std::istringstream lines(log);
    for (std::string line; std::getline(lines, line);)
      if (line.find(" fps, latency") != std::string::npos && line.rfind("0.0 fps", 0) != 0) return true;
    return false;
  };
  const ToolRun run = run_rt_camera(rt_camera_args(cap, 3000), 90, streaming, [&] { set_vivid_control(cap, "Disconnect", 1); });
  CHECK(!run.timed_out);
  CHECK(run.status == 1);
  CHECK(run.log.find("rt-camera: error: " + cap + ": VIDIOC_DQBUF: No such device (the device went away)") !=
        std::string::npos);
  unsigned long long frames = 0;  // the summary line: "rt-camera: N frames in S s: ..."
  std::istringstream lines(run.log);
  for (std::string line; std::getline(lines, line);) std::sscanf(line.c_str(), "rt-camera: %llu frames in", &frames);
  CHECK(frames > 0);
  streams_again(cap);
}
