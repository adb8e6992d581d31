// The live pipeline: a capture thread (source -> queue) and a processing thread (queue -> decode
// when needed -> processor -> sink), joined by a LatestFrameQueue. Everything is allocated in
// start(); the steady state allocates nothing.
//
// The working format is chosen once in start(): the capture format itself when the processor
// takes it (RGB24, BGR24, YUYV, NV12, I420, GREY for the engine), else a decode (MJPEG -> I420,
// YUV444 -> RGB24; for a processor that takes only RGB/grey, such as --reference: FrameDecoder's
// RGB path). Frames of a working format are handed to the processor as views of the source's
// buffer when the source can hold frames (FrameSource::holdable_frames() >= the queue's slots:
// V4L2 mmap buffers, the synthetic and Y4M sources), the buffer going back to the source when the
// frame was processed or dropped; other sources are copied into the queue on the capture thread
// (that copy is counted in decode_ms). The processed frame keeps the working format and goes to
// the sink, which converts only when its output needs another format.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "platform/frame_decoder.h"
#include "platform/frame_processor.h"
#include "platform/frame_sink.h"
#include "platform/frame_source.h"
#include "platform/latency_stats.h"
#include "platform/latest_frame_queue.h"

namespace platform {

struct PipelineOptions {
  uint64_t max_frames = 0;   // stop after this many frames reached the sink (0: until stopped)
  int queue_depth = 1;       // pending frames between the threads
  int processing_cpu = -1;   // pin the processing thread to this CPU (-1: not pinned)
  int capture_cpu = -1;
  int stall_timeout_ms = 3000;  // no frame for this long: the source is stuck (an error)
  // Live sources: run the capture thread SCHED_FIFO when the system allows it (root or
  // CAP_SYS_NICE), so a busy processing thread never delays returning buffers to the driver.
  bool realtime_capture = true;
  double sink_fps = 0;          // announced to the sink (Y4M header, V4L2 output)
  YuvOptions yuv;
};

struct PipelineResult {
  uint64_t captured = 0;       // frames the source delivered
  uint64_t processed = 0;      // frames written to the sink
  uint64_t queue_dropped = 0;  // replaced in the queue by newer frames
  uint64_t sequence_gaps = 0;  // frames missing from the source's sequence numbers
  uint64_t corrupt = 0;        // frames that failed to decode (dropped)
  // Mean wall time per processed frame of each stage on the processing thread, in ms. decode_ms
  // is all per-frame work between the frame's arrival and the processor's input being ready: the
  // decode, or the capture thread's copy for a source that cannot hold frames (0 for a view).
  double decode_ms = 0, process_ms = 0, sink_ms = 0;
  // The same stages in CPU time of the threads that ran them (the capture thread for a copy): with
  // one engine thread, what the stages cost without the time other processes held the core.
  double decode_cpu_ms = 0, process_cpu_ms = 0, sink_cpu_ms = 0;
  // The source's own clock over the run: capture times and sequence numbers of the first and last
  // frame, so the source's sustained rate is (last_sequence - first_sequence) / (last - first).
  int64_t first_capture_ns = 0, last_capture_ns = 0;
  uint64_t first_sequence = 0, last_sequence = 0;
  double source_fps() const {
    return last_capture_ns > first_capture_ns
               ? double(last_sequence - first_sequence) * 1e9 / double(last_capture_ns - first_capture_ns)
               : 0.0;
  }
  StatsSnapshot total;
  bool failed = false;
  std::string error;           // what failed, when failed
  bool source_error = false;
  SourceErrorKind source_error_kind = SourceErrorKind::kIo;
};

class Pipeline {
 public:
  Pipeline(FrameSource& source, FrameProcessor& processor, FrameSink& sink, PipelineOptions options);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Starts the source, prepares decoder, processor and sink, launches the threads. Throws what they
  // throw (SourceError, SinkError, std::invalid_argument) before any thread runs.
  void start();
  // Asks both threads to finish (async-signal-safe: only stores an atomic).
  void request_stop() { stop_.store(true); }
  bool finished() const { return finished_.load(); }
  // Waits for the threads, stops the source, closes the sink.
  PipelineResult join();

  // The window since the previous call (for the once-a-second line).
  StatsSnapshot take_window();
  const FrameFormat& output_format() const { return out_format_; }
  const FrameFormat& working_format() const { return work_format_; }
  // How frames reach the processor (valid after start()).
  enum class Input {
    kView,        // the source's buffer itself (no copy, no decode)
    kCopy,        // a copy of it in the queue (the source cannot hold frames)
    kDecode,      // decoded into the working frame (MJPEG, YUV444)
    kRgbDecode,   // decoded to RGB24 / GREY for a processor that takes nothing else
  };
  Input input_mode() const { return input_; }
  static const char* input_name(Input input);  // "view", "copy", "decode", "rgb-decode"

 private:
  void capture_loop();
  void process_loop();
  void fail(const std::string& message, bool from_source, SourceErrorKind kind);

  FrameSource& source_;
  FrameProcessor& processor_;
  FrameSink& sink_;
  PipelineOptions options_;
  FrameDecoder decoder_;
  FrameFormat work_format_, out_format_;
  Input input_ = Input::kView;
  std::unique_ptr<LatestFrameQueue> queue_;
  // The decoded working frame (kDecode, kRgbDecode) and the processed frame, tightly packed.
  std::vector<uint8_t> work_buffer_, out_buffer_;
  rt_resample::engine::FrameView work_frame_, out_frame_;
  std::thread capture_thread_, process_thread_;
  std::atomic<bool> stop_{false}, finished_{false}, capture_done_{false};
  std::atomic<uint64_t> captured_{0}, processed_{0}, gaps_{0}, corrupt_{0};

  std::mutex stats_mutex_;
  LatencyHistogram window_, total_;
  int64_t decode_ns_ = 0, process_ns_ = 0, sink_ns_ = 0;  // sums over processed frames
  int64_t decode_cpu_ns_ = 0, process_cpu_ns_ = 0, sink_cpu_ns_ = 0;
  uint64_t window_frames_ = 0;
  int64_t window_start_ns_ = 0, run_start_ns_ = 0;

  std::mutex error_mutex_;
  PipelineResult result_;
  bool started_ = false;
  std::atomic<bool> capture_realtime_{false};
  int64_t first_capture_ns_ = 0, last_capture_ns_ = 0;  // written by the capture thread, read after join
  uint64_t first_sequence_ = 0, last_sequence_ = 0;

 public:
  // Whether the capture thread got SCHED_FIFO (valid once frames flow).
  bool capture_is_realtime() const { return capture_realtime_.load(); }
};

}  // namespace platform
