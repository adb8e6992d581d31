// rt-camera: live capture -> rectify/warp -> sink, from V4L2, libcamera, files or a synthetic
// source. Capture and processing run on separate threads joined by a bounded latest-frame-wins
// queue; a stats line is printed to stderr once a second; SIGINT/SIGTERM stop it cleanly.
#include <signal.h>
#include <time.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "platform/image_sources.h"
#include "platform/libcamera_cameras.h"
#include "platform/libcamera_source.h"
#include "platform/pipeline.h"
#include "platform/synthetic_source.h"
#include "platform/v4l2_capture.h"
#include "platform/v4l2_device.h"
#include "platform/v4l2_output.h"
#include "platform/warp_processor.h"
#include "platform/warp_settings.h"
#include "platform/y4m.h"
#include "rt_resample/kernels.h"

namespace {

const char kHelp[] =
    "usage: rt-camera [options]\n"
    "       rt-camera --list-devices\n"
    "\n"
    "Live capture -> rectify/warp -> sink. Capture and processing run on separate threads with a\n"
    "bounded latest-frame-wins queue; once a second stderr shows\n"
    "  NN.N fps, latency p50 X ms p99 Y ms, dropped N\n"
    "(latency: capture timestamp to the frame leaving the sink). SIGINT/SIGTERM stop cleanly.\n"
    "\n"
    "source and format:\n"
    "  --source S        v4l2:/dev/videoN | libcamera[:ID] | synthetic | file:PATH   [synthetic]\n"
    "                    file: a .y4m stream, a still image (repeated), a directory of images or a\n"
    "                    printf pattern (frames/%04d.png)\n"
    "  --size WxH        capture size (V4L2/libcamera: the nearest the device offers, reported)\n"
    "                    [synthetic: 1280x720, devices: their current size]\n"
    "  --fps N           capture rate; the synthetic and file sources are unpaced without it\n"
    "  --format F        capture format: rgb24 bgr24 yuyv nv12 i420 grey grey16 mjpeg   [rgb24, or\n"
    "                    the nearest the device offers, reported]\n"
    "  --chroma-siting S 4:2:0 chroma siting: mpeg2 (co-sited horizontally, centred vertically),\n"
    "                    center (JPEG), topleft   [mpeg2]\n"
    "  --yuv-range R     limited | full   [limited]\n"
    "  --buffers N       driver buffers (V4L2, libcamera)   [4]\n"
    "  --loop            file sources: start again at the end\n"
    "\n"
    "processing (the GStreamer element qiwarp takes the same settings as properties):\n";
// Then platform::warp_settings_help(), then:
const char kHelpTail[] =
    "  --reference       use rt_resample's double reference path instead of the real-time engine\n"
    "  --cpu N           pin the processing thread to CPU N (--threads workers are not pinned)\n"
    "  --capture-cpu N   pin the capture thread to CPU N\n"
    "\n"
    "sink and run:\n"
    "  --sink K          null | y4m:- (stdout) | y4m:FILE | png:PATTERN (out/frame_%05d.png or a\n"
    "                    directory) | v4l2:/dev/videoN (output device)   [null]\n"
    "  --y4m-420         write Y4M as 4:2:0 (C420mpeg2) instead of 4:4:4\n"
    "  --overwrite       let png: replace existing files\n"
    "  --frames N        stop after N frames reached the sink   [until stopped]\n"
    "  --queue N         frames pending between the threads   [1]\n"
    "  --timeout MS      no frame for this long: the device is stuck, exit 1   [3000]\n"
    "  --quiet           no per-second stats line\n"
    "  --list-devices    V4L2 devices (formats, sizes, rates) and libcamera cameras\n"
    "  -h, --help        this text\n"
    "\n"
    "exit status: 0 done, 1 runtime failure (device missing, busy, vanished, stuck, I/O), 2 usage.\n";

struct Options {
  std::string source = "synthetic";
  platform::SourceRequest request;
  platform::YuvOptions yuv;
  bool loop = false;
  platform::WarpSettings warp;  // --calib, --warp, --kernel, ... (warp_setting_table())
  std::string sink = "null";
  bool reference = false, y4m420 = false, overwrite = false, quiet = false, list = false;
  platform::PipelineOptions pipeline;
};

[[noreturn]] void usage_error(const std::string& msg) {
  std::fprintf(stderr, "rt-camera: %s (see --help)\n", msg.c_str());
  std::exit(2);
}

bool is_warp_setting(const std::string& arg) {
  for (const auto& row : platform::warp_setting_table())
    if (arg == std::string("--") + row.name) return true;
  return false;
}

long parse_int(const std::string& opt, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || errno || n < lo || n > hi)
    usage_error(opt + " wants an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" + v + "'");
  return n;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(kHelp, stdout);
      std::fputs(platform::warp_settings_help().c_str(), stdout);
      std::fputs(kHelpTail, stdout);
      std::exit(0);
    } else if (a == "--source") o.source = value();
    else if (a == "--size") {
      const std::string v = value();
      const auto s = platform::parse_size(v);
      if (!s) usage_error("--size wants WxH, got '" + v + "'");
      o.request.size = *s;
    } else if (a == "--fps") {
      const std::string v = value();
      char* end = nullptr;
      o.request.fps = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(o.request.fps > 0) || o.request.fps > 10000) usage_error("--fps wants a positive rate, got '" + v + "'");
    } else if (a == "--format") {
      const std::string v = value();
      const auto f = platform::parse_pixel_format(v);
      if (!f || *f == platform::PixelFormat::kYUV444) usage_error("unknown --format '" + v + "' (rgb24 bgr24 yuyv nv12 i420 grey grey16 mjpeg)");
      o.request.format = *f;
    } else if (a == "--chroma-siting") {
      const std::string v = value();
      const auto s = platform::parse_chroma_siting(v);
      if (!s) usage_error("unknown --chroma-siting '" + v + "' (mpeg2, center, topleft)");
      o.yuv.siting = *s;
    } else if (a == "--yuv-range") {
      const std::string v = value();
      if (v == "limited") o.yuv.range = platform::YuvRange::kLimited;
      else if (v == "full") o.yuv.range = platform::YuvRange::kFull;
      else usage_error("--yuv-range is limited or full, got '" + v + "'");
    } else if (a == "--buffers") o.request.buffers = int(parse_int(a, value(), 2, 32));
    else if (a == "--loop") o.loop = true;
    else if (is_warp_setting(a)) {
      const std::string v = value();
      try {
        platform::set_warp_setting(o.warp, a.substr(2), v);
      } catch (const std::invalid_argument& e) {
        usage_error(std::string("--") + e.what());
      }
    } else if (a == "--reference") o.reference = true;
    else if (a == "--cpu") o.pipeline.processing_cpu = int(parse_int(a, value(), 0, 4095));
    else if (a == "--capture-cpu") o.pipeline.capture_cpu = int(parse_int(a, value(), 0, 4095));
    else if (a == "--sink") o.sink = value();
    else if (a == "--y4m-420") o.y4m420 = true;
    else if (a == "--overwrite") o.overwrite = true;
    else if (a == "--frames") o.pipeline.max_frames = uint64_t(parse_int(a, value(), 1, 1L << 40));
    else if (a == "--queue") o.pipeline.queue_depth = int(parse_int(a, value(), 1, 64));
    else if (a == "--timeout") o.pipeline.stall_timeout_ms = int(parse_int(a, value(), 100, 3600000));
    else if (a == "--quiet") o.quiet = true;
    else if (a == "--list-devices") o.list = true;
    else usage_error("unknown option '" + a + "'");
  }
  o.pipeline.yuv = o.yuv;
  return o;
}

std::unique_ptr<platform::FrameSource> make_source(const Options& o) {
  const std::string& s = o.source;
  if (s == "synthetic") return std::make_unique<platform::SyntheticSource>(o.request);
  if (s.rfind("v4l2:", 0) == 0) {
    if (s.size() == 5) usage_error("--source v4l2: needs a device, e.g. v4l2:/dev/video0");
    return std::make_unique<platform::V4L2Capture>(s.substr(5), o.request);
  }
  if (s == "libcamera" || s.rfind("libcamera:", 0) == 0)
    return std::make_unique<platform::LibcameraSource>(s.size() > 10 ? s.substr(10) : "", o.request);
  if (s.rfind("file:", 0) == 0) {
    const std::string path = s.substr(5);
    if (path.empty()) usage_error("--source file: needs a path");
    const bool y4m = path == "-" || (path.size() > 4 && path.compare(path.size() - 4, 4, ".y4m") == 0);
    if (y4m) return std::make_unique<platform::Y4MSource>(path, o.request, o.loop);
    return std::make_unique<platform::ImageSequenceSource>(path, o.request, o.loop ? 0 : 1);
  }
  usage_error("unknown --source '" + s + "' (v4l2:/dev/videoN, libcamera[:ID], synthetic, file:PATH)");
}

std::unique_ptr<platform::FrameSink> make_sink(const Options& o) {
  const std::string& s = o.sink;
  if (s == "null") return std::make_unique<platform::NullSink>();
  if (s.rfind("y4m:", 0) == 0 && s.size() > 4) return std::make_unique<platform::Y4MSink>(s.substr(4), o.y4m420);
  if (s.rfind("png:", 0) == 0 && s.size() > 4) return std::make_unique<platform::PngSequenceSink>(s.substr(4), o.overwrite);
  if (s.rfind("v4l2:", 0) == 0 && s.size() > 5) return std::make_unique<platform::V4L2Output>(s.substr(5));
  usage_error("unknown --sink '" + s + "' (null, y4m:-, y4m:FILE, png:PATTERN, v4l2:/dev/videoN)");
}

int list_devices() {
  std::fputs(platform::describe_v4l2_devices().c_str(), stdout);
  if (!platform::have_libcamera()) {
    std::puts("libcamera: not in this build");
    return 0;
  }
  try {
    const auto ids = platform::list_libcamera_cameras();
    if (ids.empty()) std::puts("libcamera: no cameras");
    for (const auto& id : ids) std::printf("libcamera:%s\n", id.c_str());
  } catch (const std::exception& e) {
    std::printf("libcamera: %s\n", e.what());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  if (o.list) return list_devices();

  platform::ResolvedWarp warp;
  try {
    warp = platform::resolve(o.warp);
  } catch (const std::invalid_argument& e) {
    usage_error(std::string("--") + e.what());
  }
  const rt_resample::KernelDef* kernel = warp.kernel;
  const platform::WarpProcessorOptions wopt = platform::processor_options(warp);

  auto source = make_source(o);
  auto sink = make_sink(o);
  auto processor = platform::make_warp_processor(*kernel, wopt, o.reference);

  // Stop signals are taken synchronously by this thread (sigtimedwait); the pipeline's threads
  // inherit the mask. A closed stdout pipe shows up as EPIPE in the Y4M sink, not as a signal.
  sigset_t stop_set;
  sigemptyset(&stop_set);
  sigaddset(&stop_set, SIGINT);
  sigaddset(&stop_set, SIGTERM);
  sigset_t blocked = stop_set;
  sigaddset(&blocked, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &blocked, nullptr);

  platform::PipelineOptions popt = o.pipeline;
  popt.sink_fps = o.request.fps;
  platform::Pipeline pipeline(*source, *processor, *sink, popt);
  const int64_t t0 = platform::monotonic_ns();
  try {
    pipeline.start();
  } catch (const platform::SourceError& e) {
    std::fprintf(stderr, "rt-camera: %s\n", e.what());
    return 1;
  } catch (const platform::SinkError& e) {
    std::fprintf(stderr, "rt-camera: sink: %s\n", e.what());
    return 1;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "rt-camera: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rt-camera: %s\n", e.what());
    return 1;
  }
  const double setup_ms = (platform::monotonic_ns() - t0) * 1e-6;
  std::fprintf(stderr, "rt-camera: source %s\n", source->describe().c_str());
  if (!source->notes().empty()) std::fprintf(stderr, "rt-camera: note: %s\n", source->notes().c_str());
  std::fprintf(stderr, "rt-camera: warp %s\n", processor->describe().c_str());
  std::fprintf(stderr, "rt-camera: frames %s captured, warped as %s (%s), to the sink as %s\n",
               platform::pixel_format_name(source->format()), platform::to_string(pipeline.working_format()).c_str(),
               platform::Pipeline::input_name(pipeline.input_mode()), platform::to_string(pipeline.output_format()).c_str());
  std::fprintf(stderr, "rt-camera: sink %s; setup (open, negotiate, maps, buffers) %.1f ms\n",
               sink->describe().c_str(), setup_ms);

  int signal_seen = 0;
  int64_t next_tick = platform::monotonic_ns() + 1000000000;
  while (!pipeline.finished()) {
    const int64_t wait_ns = std::max<int64_t>(1000000, std::min<int64_t>(next_tick - platform::monotonic_ns(), 100000000));
    timespec ts{time_t(wait_ns / 1000000000), long(wait_ns % 1000000000)};
    const int sig = sigtimedwait(&stop_set, nullptr, &ts);
    if (sig == SIGINT || sig == SIGTERM) {
      if (signal_seen) continue;  // already stopping
      signal_seen = sig;
      std::fprintf(stderr, "rt-camera: %s, stopping\n", sig == SIGINT ? "SIGINT" : "SIGTERM");
      pipeline.request_stop();
    }
    if (platform::monotonic_ns() >= next_tick) {
      const auto w = pipeline.take_window();
      if (!o.quiet) std::fprintf(stderr, "%s\n", platform::format_stats(w).c_str());
      next_tick += 1000000000;
    }
  }
  pipeline.request_stop();
  const platform::PipelineResult r = pipeline.join();
  std::fprintf(stderr, "rt-camera: %llu frames in %.2f s: %s (captured %llu, queue drops %llu, sequence gaps %llu)\n",
               static_cast<unsigned long long>(r.processed), r.total.seconds, platform::format_stats(r.total).c_str(),
               static_cast<unsigned long long>(r.captured), static_cast<unsigned long long>(r.queue_dropped),
               static_cast<unsigned long long>(r.sequence_gaps));
  if (r.processed)
    std::fprintf(stderr, "rt-camera: per frame on the processing thread: decode %.2f ms, warp %.2f ms, sink %.2f ms\n",
                 r.decode_ms, r.process_ms, r.sink_ms);
  if (r.processed)
    std::fprintf(stderr, "rt-camera: the same in CPU time: decode %.2f ms, warp %.2f ms, sink %.2f ms\n",
                 r.decode_cpu_ms, r.process_cpu_ms, r.sink_cpu_ms);
  if (r.failed) {
    std::fprintf(stderr, "rt-camera: error: %s\n", r.error.c_str());
    return 1;
  }
  return 0;
}
