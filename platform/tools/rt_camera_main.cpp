// rt-camera: live capture -> rectify/warp -> sink, from V4L2, libcamera, files or a synthetic
// source. Capture and processing run on separate threads joined by a bounded latest-frame-wins
// queue; a stats line is printed to stderr once a second; SIGINT/SIGTERM stop it cleanly.
#include <signal.h>
#include <time.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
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
#include "rt_resample/atomic_output.h"
#include "rt_resample/calibration.h"
#include "rt_resample/cli.h"
#include "rt_resample/kernels.h"

namespace {

const char kAbout[] =
    "Live capture -> rectify/warp -> sink. Capture and processing run on separate threads with a\n"
    "bounded latest-frame-wins queue; once a second stderr shows\n"
    "  NN.N fps, latency p50 X ms p99 Y ms, dropped N\n"
    "(latency: capture timestamp to the frame leaving the sink). SIGINT/SIGTERM stop cleanly.";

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

Options parse(int argc, char** argv) {
  namespace cli = rt_resample::cli;
  Options o;
  auto whole = [](long long lo, long long hi, int* target) {
    return [=](const std::string& v) { *target = int(cli::parse_integer(v, lo, hi)); };
  };
  cli::Parser p("rt-camera", "rt-camera [options]\nrt-camera --list-devices", kAbout);
  p.section("source and format:")
      .text("--source", "S",
            "v4l2:/dev/videoN | libcamera[:ID] | synthetic | file:PATH\nfile: a .y4m stream, a still image "
            "(repeated until --frames), a directory of images or a printf pattern (frames/%04d.png)",
            &o.source)
      .text("--size", "WxH", "capture size (V4L2/libcamera: the nearest the device offers, reported)",
            [&](const std::string& v) {
              const auto s = platform::parse_size(v);
              if (!s) throw std::invalid_argument("wants WxH, got '" + v + "'");
              o.request.size = *s;
            },
            "synthetic: 1280x720, devices: their current size")
      .text("--fps", "N", "capture rate; the synthetic and file sources are unpaced without it",
            [&](const std::string& v) { o.request.fps = cli::parse_number(v, {0, 10000, true, false}); })
      .text("--format", "F", "capture format: rgb24 bgr24 yuyv nv12 i420 grey (= gray8) grey16 mjpeg",
            [&](const std::string& v) {
              const auto f = platform::parse_pixel_format(v);
              if (!f || *f == platform::PixelFormat::kYUV444)
                throw std::invalid_argument("unknown format '" + v + "' (rgb24 bgr24 yuyv nv12 i420 grey grey16 mjpeg)");
              o.request.format = *f;
            },
            "rgb24, or the nearest the device offers, reported")
      .text("--chroma-siting", "S",
            "4:2:0 chroma siting: mpeg2 (co-sited horizontally, centred vertically), center (JPEG), topleft",
            [&](const std::string& v) {
              const auto s = platform::parse_chroma_siting(v);
              if (!s) throw std::invalid_argument("unknown chroma siting '" + v + "' (mpeg2, center, topleft)");
              o.yuv.siting = *s;
            },
            "mpeg2")
      .text("--yuv-range", "R", "limited | full",
            [&](const std::string& v) {
              if (v == "limited") o.yuv.range = platform::YuvRange::kLimited;
              else if (v == "full") o.yuv.range = platform::YuvRange::kFull;
              else throw std::invalid_argument("wants limited or full, got '" + v + "'");
            },
            "limited")
      .integer("--buffers", "N", "driver buffers (V4L2, libcamera)", &o.request.buffers, 2, 32)
      .flag("--loop", "file sources: start again at the end", &o.loop)
      .integer("--max-pixels", "N",
               "file sources: the largest image or Y4M frame, width * height, checked from the header before "
               "anything is allocated",
               &o.request.max_pixels, 1, 1LL << 40)
      .section("processing (the GStreamer element qiwarp takes the same settings as properties):");
  // The rows of platform::warp_setting_table(): the element's properties of the same names.
  for (const auto& row : platform::warp_setting_table()) {
    const std::string name = row.name;
    p.text("--" + name + (name == "calib" ? ",--undistort" : ""), row.value_name, row.help,
           [&o, name](const std::string& v) {
             try {
               platform::set_warp_setting(o.warp, name, v);
             } catch (const std::invalid_argument& e) {
               throw cli::UsageError(std::string("--") + e.what());  // e.what() starts with the name
             }
           },
           platform::warp_setting_default(row.name));
  }
  p.flag("--reference", "use rt_resample's double reference path instead of the real-time engine", &o.reference)
      .text("--cpu", "N", "pin the processing thread to CPU N (--threads workers are not pinned)",
            whole(0, 4095, &o.pipeline.processing_cpu))
      .text("--capture-cpu", "N", "pin the capture thread to CPU N", whole(0, 4095, &o.pipeline.capture_cpu))
      .section("sink and run:")
      .text("--sink", "K",
            "null | y4m:- (stdout) | y4m:FILE | png:PATTERN (out/frame_%05d.png or a directory) | "
            "v4l2:/dev/videoN (output device)",
            &o.sink)
      .flag("--y4m-420", "write Y4M as 4:2:0 (C420mpeg2) instead of 4:4:4", &o.y4m420)
      .flag("--overwrite", cli::kOverwriteHelp, &o.overwrite)
      .text("--frames", "N", "stop after N frames reached the sink",
            [&](const std::string& v) { o.pipeline.max_frames = uint64_t(cli::parse_integer(v, 1, 1LL << 40)); },
            "until stopped")
      .integer("--queue", "N", "frames pending between the threads", &o.pipeline.queue_depth, 1, 64)
      .integer("--timeout", "MS", "no frame for this long: the device is stuck, exit 1", &o.pipeline.stall_timeout_ms,
               100, 3600000)
      .flag("--quiet", "no per-second stats line", &o.quiet)
      .flag("--list-devices", "V4L2 devices (formats, sizes, rates) and libcamera cameras", &o.list)
      .epilog("exit status: 0 done, 1 runtime failure (device missing, busy, vanished, stuck, I/O), 2 usage.");
  if (auto rc = p.parse(argc, argv)) std::exit(*rc);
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
    // A still image repeats until --frames (or a signal), as a camera would; a sequence plays once
    // unless --loop.
    const bool still = path.find('%') == std::string::npos && !std::filesystem::is_directory(path);
    return std::make_unique<platform::ImageSequenceSource>(path, o.request, still || o.loop ? 0 : 1);
  }
  usage_error("unknown --source '" + s + "' (v4l2:/dev/videoN, libcamera[:ID], synthetic, file:PATH)");
}

std::unique_ptr<platform::FrameSink> make_sink(const Options& o) {
  const std::string& s = o.sink;
  if (s == "null") return std::make_unique<platform::NullSink>();
  if (s.rfind("y4m:", 0) == 0 && s.size() > 4) return std::make_unique<platform::Y4MSink>(s.substr(4), o.y4m420, o.overwrite);
  if (s.rfind("png:", 0) == 0 && s.size() > 4) return std::make_unique<platform::PngSequenceSink>(s.substr(4), o.overwrite);
  if (s.rfind("v4l2:", 0) == 0 && s.size() > 5) return std::make_unique<platform::V4L2Output>(s.substr(5));
  usage_error("unknown --sink '" + s + "' (null, y4m:-, y4m:FILE, png:PATTERN, v4l2:/dev/videoN)");
}

// Before any work: the sink's file (a Y4M file, the first PNG of a sequence) is neither an input
// (the file source, the calibration) nor, without --overwrite, an existing file.
void check_outputs(const Options& o) {
  std::string out;
  if (o.sink.rfind("y4m:", 0) == 0) out = o.sink.substr(4);
  if (o.sink.rfind("png:", 0) == 0) out = platform::PngSequenceSink(o.sink.substr(4)).first_file();
  std::vector<std::string> inputs;
  if (o.source.rfind("file:", 0) == 0) inputs.push_back(o.source.substr(5));
  if (!o.warp.calib.empty()) {
    std::string calib;
    rt_resample::StereoSide side;
    rt_resample::split_calibration_argument(o.warp.calib, &calib, &side);
    inputs.push_back(calib);
  }
  try {
    rt_resample::cli::check_outputs({out}, inputs, o.overwrite);
  } catch (const rt_resample::cli::UsageError& e) {
    usage_error(e.what());
  }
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

  check_outputs(o);
  rt_resample::cli::install_interrupt_cleanup();  // SIGHUP; SIGINT/SIGTERM are taken below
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
  // Setup (open, negotiate, maps: seconds for a large warp) runs on a thread of its own, with the
  // signals blocked as everywhere, while this one keeps taking them: SIGINT/SIGTERM during setup
  // end the process at once, by the signal, instead of after the setup.
  std::exception_ptr setup_error;
  std::atomic<bool> setup_done{false};
  std::thread setup([&] {
    try {
      pipeline.start();
    } catch (...) {
      setup_error = std::current_exception();
    }
    setup_done.store(true);
  });
  while (!setup_done.load()) {
    timespec ts{0, 20000000};
    const int sig = sigtimedwait(&stop_set, nullptr, &ts);
    if (sig == SIGINT || sig == SIGTERM) {
      std::fprintf(stderr, "rt-camera: %s during setup, exiting\n", sig == SIGINT ? "SIGINT" : "SIGTERM");
      rt_resample::cli::remove_all_temps();  // a Y4M file's temporary file
      std::signal(sig, SIG_DFL);
      sigset_t one;
      sigemptyset(&one);
      sigaddset(&one, sig);
      pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
      std::raise(sig);  // dies of it; the setup thread goes with the process
    }
  }
  setup.join();
  try {
    if (setup_error) std::rethrow_exception(setup_error);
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
