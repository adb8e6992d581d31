#include "platform/pipeline.h"

#include <pthread.h>
#include <sched.h>
#include <signal.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace platform {

namespace {
// Pins the calling thread; throws with the reason when the CPU does not exist or is not allowed.
void pin_current_thread(int cpu) {
  if (cpu < 0) return;
  if (cpu >= CPU_SETSIZE) throw std::invalid_argument("--cpu " + std::to_string(cpu) + " is out of range");
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set); err != 0)
    throw std::invalid_argument("cannot pin to CPU " + std::to_string(cpu) + ": " + std::strerror(err));
}

int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// Signals go to the thread that waits for them (rt-camera's main thread), never to the workers,
// whose blocking calls are bounded by timeouts instead.
void block_stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}
}  // namespace

Pipeline::Pipeline(FrameSource& source, FrameProcessor& processor, FrameSink& sink,
                   PipelineOptions options)
    : source_(source), processor_(processor), sink_(sink), options_(options) {}

Pipeline::~Pipeline() {
  if (started_) {
    request_stop();
    join();
  }
}

void Pipeline::start() {
  if (options_.processing_cpu >= 0 || options_.capture_cpu >= 0) {
    // Validate the CPUs now, so that a bad --cpu is an error before anything streams.
    cpu_set_t allowed;
    if (sched_getaffinity(0, sizeof allowed, &allowed) == 0) {
      for (int cpu : {options_.processing_cpu, options_.capture_cpu})
        if (cpu >= 0 && (cpu >= CPU_SETSIZE || !CPU_ISSET(cpu, &allowed)))
          throw std::invalid_argument("CPU " + std::to_string(cpu) +
                                      " is not available to this process");
    }
  }
  // Cameras are configured first and start streaming only once everything downstream is ready.
  source_.configure();
  const bool deferred = source_.configured();
  if (!deferred) source_.start();
  try {
    const Size size = source_.size();
    const PixelFormat captured = source_.format();
    decoder_.prepare_working(captured, size, options_.yuv);
    const bool hold = source_.holdable_frames() >= LatestFrameQueue::slots_for(options_.queue_depth);
    if (processor_.accepts(decoder_.working_format().format)) {
      input_ = !decoder_.passthrough() ? Input::kDecode : hold ? Input::kView : Input::kCopy;
      work_format_ = decoder_.working_format();
    } else {
      decoder_.prepare(captured, size, options_.yuv);  // the RGB path
      const bool grey = decoder_.output_format().channels == 1;
      input_ = Input::kRgbDecode;
      if (captured == PixelFormat::kRGB24 || captured == PixelFormat::kGREY) input_ = hold ? Input::kView : Input::kCopy;
      work_format_ = {grey ? rt_resample::engine::PixelFormat::kGray8 : rt_resample::engine::PixelFormat::kRgb24,
                      size.width, size.height, options_.yuv.range};
    }
    if (input_ == Input::kDecode || input_ == Input::kRgbDecode) {
      work_buffer_.assign(rt_resample::engine::packed_frame_bytes(work_format_.format, size.width, size.height), 0);
      work_frame_ = rt_resample::engine::packed_frame(work_format_.format, size.width, size.height, work_buffer_.data());
    }
    out_format_ = processor_.prepare(work_format_);
    out_buffer_.assign(rt_resample::engine::packed_frame_bytes(out_format_.format, out_format_.width, out_format_.height), 0);
    out_frame_ = rt_resample::engine::packed_frame(out_format_.format, out_format_.width, out_format_.height, out_buffer_.data());
    // Views need no room in the queue. MJPEG frames vary; a JPEG larger than the RGB image it
    // decodes to is not a camera's.
    const size_t raw = hold ? 0
                       : captured == PixelFormat::kMJPEG ? size_t(size.width) * size.height * 3
                                                         : packed_frame_bytes(captured, size.width, size.height);
    queue_ = std::make_unique<LatestFrameQueue>(raw, options_.queue_depth);
    sink_.open(out_format_, options_.sink_fps);
    if (deferred) source_.start();
  } catch (...) {
    try {
      sink_.abort();
    } catch (...) {
    }
    source_.stop();
    throw;
  }
  run_start_ns_ = window_start_ns_ = monotonic_ns();
  started_ = true;
  capture_thread_ = std::thread([this] { capture_loop(); });
  process_thread_ = std::thread([this] { process_loop(); });
}

void Pipeline::fail(const std::string& message, bool from_source, SourceErrorKind kind) {
  {
    std::lock_guard<std::mutex> lock(error_mutex_);
    if (!result_.failed) {
      result_.failed = true;
      result_.error = message;
      result_.source_error = from_source;
      result_.source_error_kind = kind;
    }
  }
  stop_.store(true);
}

void Pipeline::capture_loop() {
  block_stop_signals();
  try {
    pin_current_thread(options_.capture_cpu);
  } catch (const std::exception& e) {
    fail(e.what(), false, SourceErrorKind::kIo);
  }
  uint64_t last_sequence = 0;
  bool have_last = false;
  int64_t last_frame_ns = monotonic_ns();
  // Time spent waiting for the source alone (not for queue space): what "stuck" is measured on.
  int64_t idle_ns = 0;
  constexpr int kPollMs = 100;  // how quickly a stop request is noticed
  const bool live = source_.live();
  if (live && options_.realtime_capture) {
    // The capture thread mostly sleeps in poll(); a low real-time priority lets it take its
    // buffer back and requeue it the moment the driver is done. Refused without privileges: fine.
    sched_param sp{};
    sp.sched_priority = sched_get_priority_min(SCHED_FIFO) + 1;
    capture_realtime_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  }
  while (!stop_.load()) {
    // A pulled source produces only when there is room: nothing is generated just to be dropped.
    Slot* slot = nullptr;
    if (!live) {
      slot = queue_->begin_write_wait(kPollMs);
      if (!slot) continue;
    }
    Frame frame;
    try {
      const int64_t asked_ns = monotonic_ns();
      const AcquireStatus status = source_.acquire(frame, kPollMs);
      if (status != AcquireStatus::kFrame && slot) {
        queue_->abort_write(slot);
        slot = nullptr;
      }
      if (status == AcquireStatus::kEnd) break;
      if (status == AcquireStatus::kTimeout) {
        idle_ns += monotonic_ns() - asked_ns;
        const int64_t idle_ms = idle_ns / 1000000;
        if (idle_ms >= options_.stall_timeout_ms)
          throw SourceError(SourceErrorKind::kStuck,
                            "no frame from the source for " + std::to_string(idle_ms) +
                                " ms: the device is stuck (timeout " +
                                std::to_string(options_.stall_timeout_ms) + " ms)");
        continue;
      }
    } catch (const SourceError& e) {
      if (slot) queue_->abort_write(slot);
      fail(e.what(), true, e.kind());
      break;
    } catch (const std::exception& e) {
      if (slot) queue_->abort_write(slot);
      fail(e.what(), true, SourceErrorKind::kIo);
      break;
    }
    last_frame_ns = monotonic_ns();
    idle_ns = 0;
    if (have_last && frame.sequence > last_sequence + 1) gaps_ += frame.sequence - last_sequence - 1;
    if (!have_last) {
      first_capture_ns_ = frame.capture_ns;
      first_sequence_ = frame.sequence;
    }
    last_capture_ns_ = frame.capture_ns;
    last_sequence = frame.sequence;
    have_last = true;
    if (!slot) slot = queue_->begin_write();
    if (slot->raw.empty()) {
      // A view: the source's buffer stays with the slot until the queue recycles it.
      slot->frame = frame;
      slot->holder = &source_;
      if (!slot->frame.capture_ns) slot->frame.capture_ns = last_frame_ns;
    } else {
      const int64_t cpu0 = thread_cpu_ns();
      const bool copied = copy_frame_packed(frame, slot->raw.data(), slot->raw.size(), &slot->frame);
      slot->copy_ns = monotonic_ns() - last_frame_ns;
      slot->copy_cpu_ns = thread_cpu_ns() - cpu0;
      if (!slot->frame.capture_ns) slot->frame.capture_ns = last_frame_ns;
      source_.release(frame);
      if (!copied) {  // an oversized compressed frame
        queue_->abort_write(slot);
        ++corrupt_;
        continue;
      }
    }
    queue_->commit_write(slot);
    ++captured_;
  }
  last_sequence_ = last_sequence;
  capture_done_.store(true);
  queue_->close();
}

void Pipeline::process_loop() {
  block_stop_signals();
  try {
    pin_current_thread(options_.processing_cpu);
  } catch (const std::exception& e) {
    fail(e.what(), false, SourceErrorKind::kIo);
  }
  while (true) {
    Slot* slot = queue_->begin_read(100);
    if (!slot) {
      if (capture_done_.load()) break;
      continue;
    }
    if (stop_.load()) {  // stopping: what is still pending is not processed
      queue_->end_read(slot);
      continue;
    }
    try {
      // A working-format frame is the processor's input itself; the rest is decoded here, off the
      // capture thread, so driver buffers are never held for long.
      const Frame& f = slot->frame;
      const int64_t t0 = monotonic_ns() - slot->copy_ns;
      const int64_t c0 = thread_cpu_ns() - slot->copy_cpu_ns;
      rt_resample::engine::ConstFrameView work = rt_resample::engine::as_const(work_frame_);
      try {
        switch (input_) {
          case Input::kView:
          case Input::kCopy: work = FrameDecoder::view(f); break;
          case Input::kDecode: decoder_.decode(f, work_frame_); break;
          case Input::kRgbDecode:
            decoder_.decode(f, rt_resample::interleaved_view(work_frame_.plane[0], f.width, f.height,
                                                             work_format_.format == rt_resample::engine::PixelFormat::kGray8 ? 1 : 3));
            break;
        }
      } catch (const std::runtime_error&) {
        // A corrupt compressed frame is dropped, not fatal (webcams emit them on USB hiccups).
        queue_->end_read(slot);
        ++corrupt_;
        continue;
      }
      const int64_t t1 = monotonic_ns(), c1 = thread_cpu_ns();
      processor_.process(work, out_frame_);
      const int64_t t2 = monotonic_ns(), c2 = thread_cpu_ns();
      sink_.write(rt_resample::engine::as_const(out_frame_), f.sequence);
      const int64_t t3 = monotonic_ns(), c3 = thread_cpu_ns();
      std::lock_guard<std::mutex> lock(stats_mutex_);
      decode_ns_ += t1 - t0;
      process_ns_ += t2 - t1;
      sink_ns_ += t3 - t2;
      decode_cpu_ns_ += c1 - c0;
      process_cpu_ns_ += c2 - c1;
      sink_cpu_ns_ += c3 - c2;
    } catch (const SinkClosed&) {
      queue_->end_read(slot);
      stop_.store(true);  // the consumer went away: a clean end
      continue;
    } catch (const std::exception& e) {
      queue_->end_read(slot);
      fail(e.what(), false, SourceErrorKind::kIo);
      continue;
    }
    const int64_t latency = monotonic_ns() - slot->frame.capture_ns;
    queue_->end_read(slot);
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      window_.add(latency);
      total_.add(latency);
      ++window_frames_;
    }
    const uint64_t n = ++processed_;
    if (options_.max_frames && n >= options_.max_frames) stop_.store(true);
  }
  finished_.store(true);
}

const char* Pipeline::input_name(Input input) {
  switch (input) {
    case Input::kView: return "view";
    case Input::kCopy: return "copy";
    case Input::kDecode: return "decode";
    case Input::kRgbDecode: return "rgb-decode";
  }
  return "?";
}

StatsSnapshot Pipeline::take_window() {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  const int64_t now = monotonic_ns();
  StatsSnapshot s;
  s.seconds = (now - window_start_ns_) * 1e-9;
  s.frames = window_frames_;
  s.dropped = (queue_ ? queue_->dropped() : 0) + gaps_.load() + corrupt_.load();
  s.p50_ms = window_.quantile_ms(0.5);
  s.p99_ms = window_.quantile_ms(0.99);
  window_.clear();
  window_frames_ = 0;
  window_start_ns_ = now;
  return s;
}

PipelineResult Pipeline::join() {
  if (!started_) return result_;
  if (capture_thread_.joinable()) capture_thread_.join();
  if (process_thread_.joinable()) process_thread_.join();
  started_ = false;
  source_.stop();
  bool failed;
  {
    std::lock_guard<std::mutex> lock(error_mutex_);
    failed = result_.failed;
  }
  try {
    if (failed) sink_.abort();  // a failed run leaves no partial output file
    else sink_.close();
  } catch (const std::exception& e) {
    fail(e.what(), false, SourceErrorKind::kIo);
  }
  std::lock_guard<std::mutex> lock(error_mutex_);
  result_.captured = captured_.load();
  result_.processed = processed_.load();
  result_.queue_dropped = queue_ ? queue_->dropped() : 0;
  result_.sequence_gaps = gaps_.load();
  result_.corrupt = corrupt_.load();
  result_.first_capture_ns = first_capture_ns_;
  result_.last_capture_ns = last_capture_ns_;
  result_.first_sequence = first_sequence_;
  result_.last_sequence = last_sequence_;
  result_.total.seconds = (monotonic_ns() - run_start_ns_) * 1e-9;
  result_.total.frames = result_.processed;
  result_.total.dropped = result_.queue_dropped + result_.sequence_gaps + result_.corrupt;
  result_.total.p50_ms = total_.quantile_ms(0.5);
  result_.total.p99_ms = total_.quantile_ms(0.99);
  if (result_.processed) {
    const double n = double(result_.processed) * 1e6;
    result_.decode_ms = double(decode_ns_) / n;
    result_.process_ms = double(process_ns_) / n;
    result_.sink_ms = double(sink_ns_) / n;
    result_.decode_cpu_ms = double(decode_cpu_ns_) / n;
    result_.process_cpu_ms = double(process_cpu_ns_) / n;
    result_.sink_cpu_ms = double(sink_cpu_ns_) / n;
  }
  return result_;
}

}  // namespace platform
