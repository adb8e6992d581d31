// The GStreamer element `qiwarp`: rt_resample's real-time engine as a GstVideoFilter.
//
//   v4l2src ! video/x-raw,width=1280,height=720 ! qiwarp calib=cam.yml ! autovideosink
//
// The properties are generated from platform::warp_setting_table(), the table rt-camera's options
// come from, so names, defaults, bounds and parsing are the tools' (see docs/gstreamer.md).
//
// Threads and state:
// - The settings live under the object lock: set_property() (any thread) parses a value into a
//   copy and, when it is valid and differs, bumps `generation`.
// - The engine in use (map + Resampler) belongs to the streaming thread: set_info() (caps) builds
//   it synchronously (no frame flows yet), stop() drops it once streaming has ended. Every frame
//   runs Resampler::process() straight from the input buffer into the output buffer: no
//   allocation, no copy.
// - A change that keeps the output size, made while PLAYING, is prepared on a background thread
//   owned by the element (the "worker", started at the first such change, joined by stop() and
//   finalize()): the frame that sees the new generation hands a copy of the settings to the worker
//   and is processed with the current engine, like every frame after it until the new engine is
//   ready; the first frame after that swaps it in (streaming thread, under worker_lock: two
//   pointer moves). So each frame comes entirely from the old or entirely from the new settings,
//   and no frame waits for a preparation. At most one preparation runs, plus one pending job: a
//   change made meanwhile replaces the pending job (the latest settings win). The engine the swap
//   replaced is handed back to the worker to free (freeing a 1080p engine takes milliseconds).
// - A change made while the element is not PLAYING (READY, PAUSED, the preroll) or before the
//   first frame is applied synchronously by the next frame: nothing is streaming in real time, and
//   it makes the frame it applies to deterministic.
// - A preparation that fails on the worker (a calibration that cannot be read or is for another
//   size) posts GST_ELEMENT_ERROR from the worker, unless a newer change is already pending; the
//   next frame returns GST_FLOW_ERROR (the stream stops, as a failure in set_info does).
// - A warp that changes the output size cannot be written into the buffer negotiated for the
//   old size: set_property() asks for renegotiation (gst_base_transform_reconfigure_src), the
//   base class renegotiates before the next buffer and set_info() rebuilds for the new caps
//   (synchronously; results of older caps still on the worker are dropped by `epoch`).
// - Lock order: worker_lock is never taken with the object lock held.
// - No C++ exception crosses into GStreamer: every entry point catches, posts GST_ELEMENT_ERROR
//   with the exception's message and returns FALSE / GST_FLOW_ERROR.
#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>
#include <gst/video/gstvideofilter.h>
#include <gst/video/video.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

#include "platform/warp_settings.h"
#include "rt_resample/engine/pixel_format.h"
#include "rt_resample/engine/resampler.h"

#ifndef QIWARP_VERSION
#define QIWARP_VERSION "0.0.0"
#endif

GST_DEBUG_CATEGORY_STATIC(gst_qiwarp_debug);
#define GST_CAT_DEFAULT gst_qiwarp_debug

namespace {

using rt_resample::engine::PixelFormat;

// The GStreamer formats the engine reads and writes natively. The 4-byte RGB orders all map to
// kRgba32: its four channels are resampled alike, so their order does not matter. 16-bit gray is
// the engine's native-endian kGray16, so the caps name the host's byte order.
struct FormatRow {
  GstVideoFormat gst;
  PixelFormat engine;
};
constexpr FormatRow kFormats[] = {
    {GST_VIDEO_FORMAT_GRAY8, PixelFormat::kGray8},
#if G_BYTE_ORDER == G_LITTLE_ENDIAN
    {GST_VIDEO_FORMAT_GRAY16_LE, PixelFormat::kGray16},
#else
    {GST_VIDEO_FORMAT_GRAY16_BE, PixelFormat::kGray16},
#endif
    {GST_VIDEO_FORMAT_RGB, PixelFormat::kRgb24},
    {GST_VIDEO_FORMAT_BGR, PixelFormat::kBgr24},
    {GST_VIDEO_FORMAT_RGBA, PixelFormat::kRgba32},
    {GST_VIDEO_FORMAT_BGRA, PixelFormat::kRgba32},
    {GST_VIDEO_FORMAT_ARGB, PixelFormat::kRgba32},
    {GST_VIDEO_FORMAT_ABGR, PixelFormat::kRgba32},
    {GST_VIDEO_FORMAT_RGBx, PixelFormat::kRgba32},
    {GST_VIDEO_FORMAT_BGRx, PixelFormat::kRgba32},
    {GST_VIDEO_FORMAT_xRGB, PixelFormat::kRgba32},
    {GST_VIDEO_FORMAT_xBGR, PixelFormat::kRgba32},
    {GST_VIDEO_FORMAT_YUY2, PixelFormat::kYuyv},
    {GST_VIDEO_FORMAT_NV12, PixelFormat::kNv12},
    {GST_VIDEO_FORMAT_I420, PixelFormat::kI420},
    // The same layouts with U and V swapped: both chroma planes (or both interleaved chroma
    // samples) are resampled alike on the same grid, so their order does not matter either.
    {GST_VIDEO_FORMAT_NV21, PixelFormat::kNv12},
    {GST_VIDEO_FORMAT_YV12, PixelFormat::kI420},
};

const FormatRow* find_format(GstVideoFormat f) {
  for (const FormatRow& r : kFormats)
    if (r.gst == f) return &r;
  return nullptr;
}

// "GRAY8, GRAY16_LE, ..." for caps strings and messages.
std::string format_list() {
  std::string s;
  for (const FormatRow& r : kFormats) {
    if (!s.empty()) s += ", ";
    s += gst_video_format_to_string(r.gst);
  }
  return s;
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// The output size the settings give for `in`: a resize warp sets it, every other warp keeps it
// (build_warp_map's maps have the input's size; set_info checks that the map agrees).
platform::Size output_size(const platform::WarpSpec& warp, platform::Size in) {
  return warp.kind == platform::WarpSpec::Kind::kResize ? warp.resize_to : in;
}

using Engine = std::unique_ptr<rt_resample::engine::Resampler>;

// What one preparation needs: the settings and the negotiated format and sizes.
struct Job {
  platform::WarpSettings settings;
  guint64 generation = 0;  // of `settings`
  guint64 epoch = 0;       // of the caps (see GstQiwarpPrivate::epoch)
  PixelFormat format = PixelFormat::kGray8;
  platform::Size in, out;
};

// Builds the map and the engine for `job` (throws with the reason). This is the only place that
// allocates: once per caps or property change, never per frame.
Engine prepare(const Job& job, std::string* description) {
  const platform::ResolvedWarp r = platform::resolve(job.settings);
  const rt_resample::CoordMap map = platform::build_warp_map(r, job.in, description);
  if (map.width != job.out.width || map.height != job.out.height)
    throw std::invalid_argument("warp " + job.settings.warp + " gives " + size_text(map.width, map.height) +
                                " frames but the output caps are " + size_text(job.out.width, job.out.height));
  rt_resample::engine::ResamplerOptions opt;
  opt.border = r.border;
  opt.arithmetic = r.arithmetic;
  opt.threads = r.threads;
  return std::make_unique<rt_resample::engine::Resampler>(*r.kernel, job.format, job.in.width, job.in.height, map,
                                                          opt);
}

}  // namespace

// C++ state of one element, created in instance_init and destroyed in finalize.
struct GstQiwarpPrivate {
  // Under the object lock.
  platform::WarpSettings settings;
  guint64 generation = 1;  // bumped by every effective property change
  bool sync_next = false;  // a change made while not PLAYING: the next frame applies it itself
  // Values rejected before streaming started, by property: start() fails with them (see
  // gst_qiwarp_set_property). A later valid value of the same property removes its entry.
  std::map<std::string, std::string> rejected;
  std::string warned_formats;  // the unsupported formats last warned about (once, not per query)

  // Streaming thread only (and stop(), once streaming has ended).
  Engine resampler;
  guint64 built_generation = 0;      // the settings `resampler` was built from
  guint64 requested_generation = 0;  // the newest settings built or handed to the worker
  bool streamed = false;             // a frame was processed since start()
  PixelFormat format = PixelFormat::kGray8;
  platform::Size in, out;  // the negotiated sizes

  // The background preparation. The thread is started by the streaming thread, joined by stop()
  // and finalize(); the rest is under worker_lock.
  std::thread worker;
  std::mutex worker_lock;
  std::condition_variable worker_wake;
  bool worker_quit = false;
  guint64 worker_serial = 1;   // of the current worker thread
  std::optional<Job> pending;  // the next job (a newer change replaces it)
  guint64 epoch = 1;           // bumped by set_info() and stop(): jobs of older caps are dropped
  // The finished preparation, until a frame takes it.
  Engine ready;
  bool ready_failed = false;   // the preparation failed (the worker posted the error)
  guint64 ready_generation = 0, ready_epoch = 0;
  std::string ready_description;
  double ready_ms = 0;
  std::atomic<bool> has_ready{false};  // read without the lock by every frame
  Engine retired;                      // replaced by a swap, freed by the worker
};

struct GstQiwarp {
  GstVideoFilter parent;
  GstQiwarpPrivate* priv;
};

struct GstQiwarpClass {
  GstVideoFilterClass parent_class;
};

G_BEGIN_DECLS
GType gst_qiwarp_get_type(void);
G_END_DECLS
#define GST_TYPE_QIWARP (gst_qiwarp_get_type())
#define GST_QIWARP(obj) (G_TYPE_CHECK_INSTANCE_CAST((obj), GST_TYPE_QIWARP, GstQiwarp))

G_DEFINE_TYPE(GstQiwarp, gst_qiwarp, GST_TYPE_VIDEO_FILTER)

namespace {

// Property ids are the table's rows, 1-based (0 is reserved by GObject).
const platform::WarpSettingInfo* property_row(guint prop_id) {
  const auto& table = platform::warp_setting_table();
  return prop_id >= 1 && prop_id <= table.size() ? &table[prop_id - 1] : nullptr;
}

bool same_value(const platform::WarpSettingInfo& row, const platform::WarpSettings& a,
                const platform::WarpSettings& b) {
  if (row.type == platform::WarpSettingInfo::Type::kString)
    return platform::get_warp_setting(a, row.name) == platform::get_warp_setting(b, row.name);
  // Numbers compared exactly: get_warp_setting's text (6 significant digits) would hide small changes.
  return platform::get_warp_number(a, row.name) == platform::get_warp_number(b, row.name);
}

// Posts the exception's message as an element error. A runtime_error comes from reading or
// parsing a file (the calibration); the rest are values or caps that do not fit.
void post_error(GstQiwarp* self, const std::exception& e, const char* where) {
  if (dynamic_cast<const std::runtime_error*>(&e))
    GST_ELEMENT_ERROR(self, RESOURCE, OPEN_READ, ("%s", e.what()), ("%s", where));
  else
    GST_ELEMENT_ERROR(self, STREAM, FORMAT, ("%s", e.what()), ("%s", where));
}

// The settings and their generation, copied under the object lock. With `sync`: whether a change
// made while not PLAYING asks the caller to apply them synchronously, a request this settles.
platform::WarpSettings snapshot(GstQiwarp* self, guint64* generation, bool* sync = nullptr) {
  GST_OBJECT_LOCK(self);
  platform::WarpSettings s = self->priv->settings;
  *generation = self->priv->generation;
  if (sync) *sync = self->priv->sync_next;
  if (sync) self->priv->sync_next = false;
  GST_OBJECT_UNLOCK(self);
  return s;
}

Job job_for(GstQiwarpPrivate* p, platform::WarpSettings s, guint64 generation) {
  Job job;
  job.settings = std::move(s);
  job.generation = generation;
  job.format = p->format;
  job.in = p->in;
  job.out = p->out;
  return job;
}

// Builds the engine for `s` on the calling (streaming) thread and makes it the current one.
void rebuild(GstQiwarp* self, const platform::WarpSettings& s, guint64 generation) {
  GstQiwarpPrivate* p = self->priv;
  const gint64 start_us = g_get_monotonic_time();
  std::string description;
  Engine next = prepare(job_for(p, s, generation), &description);
  // The old engine (and its worker pool) goes only once the new one is complete.
  p->resampler = std::move(next);
  p->built_generation = generation;
  p->requested_generation = std::max(p->requested_generation, generation);
  GST_INFO_OBJECT(self, "%s: %s, prepared in %.1f ms (synchronously)", description.c_str(),
                  p->resampler->describe().c_str(), (g_get_monotonic_time() - start_us) / 1000.0);
}

// The worker's loop: frees retired engines, builds the pending job, publishes the result.
void worker_main(GstQiwarp* self, guint64 serial) {
  GstQiwarpPrivate* p = self->priv;
  std::unique_lock<std::mutex> lock(p->worker_lock);
  const auto quit = [p, serial] { return p->worker_quit || p->worker_serial != serial; };
  for (;;) {
    p->worker_wake.wait(lock, [&] { return quit() || p->pending || p->retired; });
    if (quit()) return;
    Engine retired = std::move(p->retired);
    std::optional<Job> job = std::move(p->pending);
    p->pending.reset();
    lock.unlock();
    retired.reset();
    if (!job) {
      lock.lock();
      continue;
    }
    const gint64 start_us = g_get_monotonic_time();
    std::string description, failure;
    bool resource = false;
    Engine built;
    try {
      built = prepare(*job, &description);
    } catch (const std::exception& e) {
      failure = e.what();
      resource = dynamic_cast<const std::runtime_error*>(&e) != nullptr;
    } catch (...) {
      failure = "unknown exception preparing the warp";
    }
    const double ms = (g_get_monotonic_time() - start_us) / 1000.0;
    if (!failure.empty()) {
      lock.lock();
      // Superseded by a newer change, or for caps / a stream that are gone: nobody needs it.
      const bool wanted = !quit() && !p->pending && job->epoch == p->epoch;
      lock.unlock();
      if (wanted) {
        // Posted from here, outside the lock, before the frame that stops the stream.
        if (resource)
          GST_ELEMENT_ERROR(self, RESOURCE, OPEN_READ, ("%s", failure.c_str()),
                            ("preparing the warp for a property change"));
        else
          GST_ELEMENT_ERROR(self, STREAM, FORMAT, ("%s", failure.c_str()), ("preparing the warp for a property change"));
      }
      lock.lock();
      if (quit()) return;
      if (wanted && job->epoch == p->epoch) {
        Engine dropped = std::move(p->ready);
        p->ready_failed = true;
        p->ready_generation = job->generation;
        p->ready_epoch = job->epoch;
        p->has_ready.store(true, std::memory_order_release);
        lock.unlock();
        dropped.reset();
        lock.lock();
      }
      continue;
    }
    lock.lock();
    if (quit()) return;  // `built` is freed on the way out
    if (job->epoch != p->epoch) {
      lock.unlock();
      built.reset();
      lock.lock();
      continue;
    }
    // A result no frame took yet is replaced by this newer one.
    Engine dropped = std::move(p->ready);
    Engine retired_meanwhile = std::move(p->retired);
    p->ready = std::move(built);
    p->ready_failed = false;
    p->ready_generation = job->generation;
    p->ready_epoch = job->epoch;
    p->ready_description = std::move(description);
    p->ready_ms = ms;
    p->has_ready.store(true, std::memory_order_release);
    lock.unlock();
    dropped.reset();
    retired_meanwhile.reset();
    lock.lock();
  }
}

// Hands `job` to the worker (started here the first time). False if the thread cannot be started.
bool submit(GstQiwarp* self, Job job) {
  GstQiwarpPrivate* p = self->priv;
  {
    std::lock_guard<std::mutex> lock(p->worker_lock);
    job.epoch = p->epoch;
    p->pending = std::move(job);
  }
  if (!p->worker.joinable()) {
    try {
      p->worker = std::thread(worker_main, self, p->worker_serial);
    } catch (const std::system_error& e) {
      GST_WARNING_OBJECT(self, "cannot start the preparation thread (%s): preparing synchronously", e.what());
      std::lock_guard<std::mutex> lock(p->worker_lock);
      p->pending.reset();
      return false;
    }
  }
  p->worker_wake.notify_one();
  return true;
}

// The engine a swap replaced (or a result that came too late) goes to the worker to free; without
// a worker it is freed here.
void retire(GstQiwarpPrivate* p, Engine old) {
  if (!old) return;
  Engine here;
  {
    std::lock_guard<std::mutex> lock(p->worker_lock);
    if (!p->worker.joinable() || p->worker_quit) {
      here = std::move(old);
    } else {
      here = std::move(p->retired);  // normally empty: the worker emptied it when publishing
      p->retired = std::move(old);
    }
  }
  p->worker_wake.notify_one();
  here.reset();
}

// Drops whatever the worker has or will produce for the current caps (a new caps or a
// synchronous rebuild makes it obsolete).
void invalidate_worker(GstQiwarpPrivate* p) {
  Engine dropped;
  {
    std::lock_guard<std::mutex> lock(p->worker_lock);
    ++p->epoch;
    p->pending.reset();
    dropped = std::move(p->ready);
    p->ready_failed = false;
    p->has_ready.store(false, std::memory_order_relaxed);
  }
  dropped.reset();
}

// Stops and joins the worker and frees everything it held. Streaming has ended (stop) or the
// element is being finalized.
void shut_down_worker(GstQiwarpPrivate* p) {
  {
    std::lock_guard<std::mutex> lock(p->worker_lock);
    p->worker_quit = true;
    ++p->worker_serial;  // a detached worker (below) sees it is not the current one
    ++p->epoch;
    p->pending.reset();
  }
  p->worker_wake.notify_one();
  if (p->worker.joinable()) {
    // A bus sync handler in the worker (it posts errors) could set the element to NULL.
    if (p->worker.get_id() == std::this_thread::get_id()) p->worker.detach();
    else p->worker.join();
  }
  std::lock_guard<std::mutex> lock(p->worker_lock);
  p->ready.reset();
  p->retired.reset();
  p->ready_failed = false;
  p->has_ready.store(false, std::memory_order_relaxed);
  p->worker_quit = false;
}

// At a frame boundary: takes the worker's result. A newer engine for the current caps replaces the
// current one; false when the preparation failed (its error is already on the bus).
bool take_ready(GstQiwarp* self) {
  GstQiwarpPrivate* p = self->priv;
  Engine next;
  bool failed, current;
  guint64 generation;
  std::string description;
  double ms;
  {
    std::lock_guard<std::mutex> lock(p->worker_lock);
    next = std::move(p->ready);
    failed = p->ready_failed;
    generation = p->ready_generation;
    current = p->ready_epoch == p->epoch && generation > p->built_generation;
    description = std::move(p->ready_description);  // moved: no allocation
    ms = p->ready_ms;
    p->ready_failed = false;
    p->has_ready.store(false, std::memory_order_relaxed);
  }
  if (!current) {
    retire(p, std::move(next));
    return true;
  }
  if (failed) return false;
  Engine old = std::move(p->resampler);
  p->resampler = std::move(next);
  p->built_generation = generation;
  GST_INFO_OBJECT(self, "%s: %s, prepared in %.1f ms in the background, in use from this frame", description.c_str(),
                  p->resampler->describe().c_str(), ms);
  retire(p, std::move(old));
  return true;
}

// When caps name only formats qiwarp cannot process, say which and what it takes, on the bus:
// otherwise the pipeline stops with upstream's bare "not-negotiated". A warning, not an error:
// the same queries also probe (an element may try several formats). Caps with format lists or
// supported formats give no verdict.
void warn_if_unsupported_format(GstQiwarp* self, GstCaps* caps) {
  if (!caps || gst_caps_is_any(caps) || gst_caps_is_empty(caps)) return;
  std::string names;
  for (guint i = 0; i < gst_caps_get_size(caps); ++i) {
    const GstStructure* st = gst_caps_get_structure(caps, i);
    if (!gst_structure_has_name(st, "video/x-raw")) return;
    const char* f = gst_structure_get_string(st, "format");
    if (!f || find_format(gst_video_format_from_string(f))) return;
    if (names.find(f) == std::string::npos) names += names.empty() ? f : std::string(", ") + f;
  }
  GST_OBJECT_LOCK(self);
  const bool fresh = self->priv->warned_formats != names;
  self->priv->warned_formats = names;
  GST_OBJECT_UNLOCK(self);
  if (!fresh) return;
  const std::string formats = format_list();
  GST_ELEMENT_WARNING(self, STREAM, FORMAT,
                      ("qiwarp cannot process %s frames: it takes %s (no conversion inside); put videoconvert "
                       "before qiwarp",
                       names.c_str(), formats.c_str()),
                      (nullptr));
}

}  // namespace

static void gst_qiwarp_set_property(GObject* object, guint prop_id, const GValue* value, GParamSpec* pspec) {
  GstQiwarp* self = GST_QIWARP(object);
  const platform::WarpSettingInfo* row = property_row(prop_id);
  if (!row) {
    G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
    return;
  }
  // A bad value is rejected here and the old value stays (GStreamer's convention for invalid
  // property values, and a live stream keeps running on the settings it had). Given before the
  // stream starts (gst-launch, an application's setup), it is also remembered: start() then fails
  // with an element error naming it, rather than running with settings the user did not ask for.
  std::string error;
  bool changed = false, size_may_change = false;
  GST_OBJECT_LOCK(self);
  GstQiwarpPrivate* p = self->priv;
  try {
    platform::WarpSettings next = p->settings;
    switch (row->type) {
      case platform::WarpSettingInfo::Type::kString: {
        const char* v = g_value_get_string(value);
        // NULL (e.g. g_object_set(..., NULL)) restores the default.
        platform::set_warp_setting(next, row->name, v ? std::string(v) : platform::warp_setting_default(row->name));
        break;
      }
      case platform::WarpSettingInfo::Type::kDouble:
        platform::set_warp_setting(next, row->name, g_value_get_double(value));
        break;
      case platform::WarpSettingInfo::Type::kInt:
        platform::set_warp_setting(next, row->name, double(g_value_get_int(value)));
        break;
    }
    p->rejected.erase(row->name);
    if (!same_value(*row, next, p->settings)) {
      p->settings = std::move(next);
      ++p->generation;
      // Not streaming in real time (READY, PAUSED, the preroll): the next frame applies it itself.
      if (GST_STATE(self) != GST_STATE_PLAYING) p->sync_next = true;
      changed = true;
      size_may_change = std::string(row->name) == "warp";
    }
  } catch (...) {
    try {
      throw;
    } catch (const std::exception& e) {
      error = e.what();
    } catch (...) {
      error = "unknown exception";
    }
    if (GST_STATE(self) < GST_STATE_PAUSED && GST_STATE_PENDING(self) < GST_STATE_PAUSED)
      p->rejected[row->name] = error;
  }
  GST_OBJECT_UNLOCK(self);
  if (!error.empty()) {
    g_warning("qiwarp %s: %s (keeping the previous value)", row->name, error.c_str());
    GST_ELEMENT_WARNING(self, LIBRARY, SETTINGS, ("%s", error.c_str()), ("property %s rejected", row->name));
  } else if (changed) {
    GST_DEBUG_OBJECT(self, "%s changed", row->name);
    if (size_may_change) gst_base_transform_reconfigure_src(GST_BASE_TRANSFORM(self));
  }
}

static void gst_qiwarp_get_property(GObject* object, guint prop_id, GValue* value, GParamSpec* pspec) {
  GstQiwarp* self = GST_QIWARP(object);
  const platform::WarpSettingInfo* row = property_row(prop_id);
  if (!row) {
    G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
    return;
  }
  std::string text;
  double number = 0;
  GST_OBJECT_LOCK(self);
  try {
    if (row->type == platform::WarpSettingInfo::Type::kString)
      text = platform::get_warp_setting(self->priv->settings, row->name);
    else
      number = platform::get_warp_number(self->priv->settings, row->name);
  } catch (const std::exception& e) {
    GST_ERROR_OBJECT(self, "%s: %s", row->name, e.what());
  } catch (...) {
    GST_ERROR_OBJECT(self, "%s: unknown exception", row->name);
  }
  GST_OBJECT_UNLOCK(self);
  switch (row->type) {
    case platform::WarpSettingInfo::Type::kString:
      g_value_set_string(value, text.c_str());
      break;
    case platform::WarpSettingInfo::Type::kDouble:
      g_value_set_double(value, number);
      break;
    case platform::WarpSettingInfo::Type::kInt:
      g_value_set_int(value, int(number));
      break;
  }
}

static void gst_qiwarp_finalize(GObject* object) {
  GstQiwarp* self = GST_QIWARP(object);
  shut_down_worker(self->priv);  // normally done by stop(): no thread outlives the element
  delete self->priv;
  self->priv = nullptr;
  G_OBJECT_CLASS(gst_qiwarp_parent_class)->finalize(object);
}

// Width and height through the warp; everything else (format, framerate, pixel aspect ratio,
// colorimetry) passes unchanged. A resize maps every input size to WxH, so towards the sink any
// size fits as long as the src side admits WxH.
static GstCaps* gst_qiwarp_transform_caps(GstBaseTransform* trans, GstPadDirection direction, GstCaps* caps,
                                          GstCaps* filter) {
  GstQiwarp* self = GST_QIWARP(trans);
  guint64 generation = 0;
  const platform::WarpSettings s = snapshot(self, &generation);
  platform::WarpSpec warp;
  try {
    warp = platform::WarpSpec::parse(s.warp);
  } catch (const std::exception& e) {
    GST_WARNING_OBJECT(self, "warp %s: %s", s.warp.c_str(), e.what());
    return gst_caps_new_empty();
  } catch (...) {
    return gst_caps_new_empty();
  }
  GstCaps* out;
  if (gst_caps_is_any(caps) || warp.kind != platform::WarpSpec::Kind::kResize) {
    out = gst_caps_ref(caps);
  } else {
    out = gst_caps_new_empty();
    const int w = warp.resize_to.width, h = warp.resize_to.height;
    for (guint i = 0; i < gst_caps_get_size(caps); ++i) {
      GstStructure* st = gst_structure_copy(gst_caps_get_structure(caps, i));
      if (direction == GST_PAD_SINK) {
        gst_structure_set(st, "width", G_TYPE_INT, w, "height", G_TYPE_INT, h, nullptr);
      } else {
        GValue vw = G_VALUE_INIT, vh = G_VALUE_INIT;
        g_value_init(&vw, G_TYPE_INT);
        g_value_init(&vh, G_TYPE_INT);
        g_value_set_int(&vw, w);
        g_value_set_int(&vh, h);
        const GValue* cw = gst_structure_get_value(st, "width");
        const GValue* ch = gst_structure_get_value(st, "height");
        const bool fits = (!cw || gst_value_can_intersect(cw, &vw)) && (!ch || gst_value_can_intersect(ch, &vh));
        g_value_unset(&vw);
        g_value_unset(&vh);
        if (!fits) {
          gst_structure_free(st);
          continue;
        }
        gst_structure_set(st, "width", GST_TYPE_INT_RANGE, 1, G_MAXINT, "height", GST_TYPE_INT_RANGE, 1, G_MAXINT,
                          nullptr);
      }
      GstCapsFeatures* f = gst_caps_get_features(caps, i);
      out = gst_caps_merge_structure_full(out, st, f ? gst_caps_features_copy(f) : nullptr);
    }
  }
  if (filter) {
    GstCaps* both = gst_caps_intersect_full(filter, out, GST_CAPS_INTERSECT_FIRST);
    gst_caps_unref(out);
    out = both;
  }
  GST_DEBUG_OBJECT(self, "%s %" GST_PTR_FORMAT " -> %" GST_PTR_FORMAT,
                   direction == GST_PAD_SINK ? "sink" : "src", caps, out);
  return out;
}

static gboolean gst_qiwarp_accept_caps(GstBaseTransform* trans, GstPadDirection direction, GstCaps* caps) {
  const gboolean ok = GST_BASE_TRANSFORM_CLASS(gst_qiwarp_parent_class)->accept_caps(trans, direction, caps);
  if (!ok && direction == GST_PAD_SINK) warn_if_unsupported_format(GST_QIWARP(trans), caps);
  return ok;
}

static gboolean gst_qiwarp_query(GstBaseTransform* trans, GstPadDirection direction, GstQuery* query) {
  const gboolean ok = GST_BASE_TRANSFORM_CLASS(gst_qiwarp_parent_class)->query(trans, direction, query);
  // Upstream asking with a filter of unsupported formats only (e.g. a capsfilter format=UYVY).
  if (ok && direction == GST_PAD_SINK && GST_QUERY_TYPE(query) == GST_QUERY_CAPS) {
    GstCaps *filter = nullptr, *result = nullptr;
    gst_query_parse_caps(query, &filter);
    gst_query_parse_caps_result(query, &result);
    if (filter && result && gst_caps_is_empty(result)) warn_if_unsupported_format(GST_QIWARP(trans), filter);
  }
  return ok;
}

static gboolean gst_qiwarp_start(GstBaseTransform* trans) {
  GstQiwarp* self = GST_QIWARP(trans);
  std::string rejected;
  GST_OBJECT_LOCK(self);
  for (const auto& [name, message] : self->priv->rejected) rejected += (rejected.empty() ? "" : "; ") + message;
  GST_OBJECT_UNLOCK(self);
  if (!rejected.empty()) {
    GST_ELEMENT_ERROR(self, LIBRARY, SETTINGS, ("%s", rejected.c_str()), ("a property value was rejected"));
    return FALSE;
  }
  return TRUE;
}

static gboolean gst_qiwarp_stop(GstBaseTransform* trans) {
  GstQiwarp* self = GST_QIWARP(trans);
  GstQiwarpPrivate* p = self->priv;
  // Streaming has stopped: nothing else touches the engine. A preparation still running is
  // waited for (it cannot be interrupted; at 1920x1080 it takes up to a few hundred ms).
  shut_down_worker(p);
  p->resampler.reset();
  p->built_generation = 0;
  p->requested_generation = 0;
  p->streamed = false;
  return TRUE;
}

static gboolean gst_qiwarp_set_info(GstVideoFilter* filter, GstCaps* incaps, GstVideoInfo* in_info,
                                    GstCaps* outcaps, GstVideoInfo* out_info) {
  GstQiwarp* self = GST_QIWARP(filter);
  GstQiwarpPrivate* p = self->priv;
  const FormatRow* fmt = find_format(GST_VIDEO_INFO_FORMAT(in_info));
  if (!fmt || GST_VIDEO_INFO_FORMAT(out_info) != GST_VIDEO_INFO_FORMAT(in_info)) {
    // The pad templates prevent this; kept so a template change cannot reach the engine.
    GST_ELEMENT_ERROR(self, CORE, NEGOTIATION,
                      ("qiwarp cannot turn %" GST_PTR_FORMAT " into %" GST_PTR_FORMAT, incaps, outcaps), (nullptr));
    return FALSE;
  }
  p->format = fmt->engine;
  p->in = {GST_VIDEO_INFO_WIDTH(in_info), GST_VIDEO_INFO_HEIGHT(in_info)};
  p->out = {GST_VIDEO_INFO_WIDTH(out_info), GST_VIDEO_INFO_HEIGHT(out_info)};
  p->resampler.reset();
  invalidate_worker(p);  // a preparation for the old caps is of no use
  try {
    guint64 generation = 0;
    bool sync = false;
    const platform::WarpSettings s = snapshot(self, &generation, &sync);  // built right here
    rebuild(self, s, generation);
    p->requested_generation = generation;
  } catch (const std::exception& e) {
    post_error(self, e, "preparing the warp for the negotiated caps");
    return FALSE;
  } catch (...) {
    GST_ELEMENT_ERROR(self, LIBRARY, FAILED, ("unknown exception preparing the warp"), (nullptr));
    return FALSE;
  }
  return TRUE;
}

namespace {
template <typename Byte>
rt_resample::engine::BasicFrameView<Byte> frame_view(GstVideoFrame* f, PixelFormat format) {
  rt_resample::engine::BasicFrameView<Byte> v;
  v.format = format;
  v.width = GST_VIDEO_FRAME_WIDTH(f);
  v.height = GST_VIDEO_FRAME_HEIGHT(f);
  const int planes = std::min<int>(rt_resample::engine::plane_count(format), GST_VIDEO_FRAME_N_PLANES(f));
  for (int i = 0; i < planes; ++i) {
    v.plane[i] = static_cast<Byte*>(GST_VIDEO_FRAME_PLANE_DATA(f, i));
    v.stride[i] = GST_VIDEO_FRAME_PLANE_STRIDE(f, i);
  }
  return v;
}
}  // namespace

static GstFlowReturn gst_qiwarp_transform_frame(GstVideoFilter* filter, GstVideoFrame* inframe,
                                                GstVideoFrame* outframe) {
  GstQiwarp* self = GST_QIWARP(filter);
  GstQiwarpPrivate* p = self->priv;
  try {
    GST_OBJECT_LOCK(self);
    const bool changed = p->generation != p->requested_generation;
    GST_OBJECT_UNLOCK(self);
    if (changed || !p->resampler) {
      guint64 generation = 0;
      bool sync = false;
      const platform::WarpSettings s = snapshot(self, &generation, &sync);
      if (output_size(platform::WarpSpec::parse(s.warp), p->in) != p->out) {
        // The new warp needs other caps: renegotiation (asked for by set_property, re-asked here
        // in case it raced with this buffer) rebuilds before the next buffer. This frame still
        // fits the old engine.
        gst_base_transform_reconfigure_src(GST_BASE_TRANSFORM(self));
        if (!p->resampler) return GST_BASE_TRANSFORM_FLOW_DROPPED;
      } else {
        if (sync || !p->streamed || !p->resampler) {
          // Nothing streams in real time yet: this frame applies the change itself.
          invalidate_worker(p);
          rebuild(self, s, generation);
        } else if (submit(self, job_for(p, s, generation))) {
          // This frame and the next ones use the current engine until the new one is ready.
          p->requested_generation = generation;
        } else {
          rebuild(self, s, generation);
        }
      }
    }
    if (p->has_ready.load(std::memory_order_acquire) && !take_ready(self))
      return GST_FLOW_ERROR;  // the worker posted the error
    p->resampler->process(frame_view<const uint8_t>(inframe, p->format), frame_view<uint8_t>(outframe, p->format));
    p->streamed = true;
  } catch (const std::exception& e) {
    post_error(self, e, "processing a frame");
    return GST_FLOW_ERROR;
  } catch (...) {
    GST_ELEMENT_ERROR(self, LIBRARY, FAILED, ("unknown exception processing a frame"), (nullptr));
    return GST_FLOW_ERROR;
  }
  return GST_FLOW_OK;
}

static void gst_qiwarp_class_init(GstQiwarpClass* klass) {
  GObjectClass* gobject_class = G_OBJECT_CLASS(klass);
  GstElementClass* element_class = GST_ELEMENT_CLASS(klass);
  GstBaseTransformClass* trans_class = GST_BASE_TRANSFORM_CLASS(klass);
  GstVideoFilterClass* filter_class = GST_VIDEO_FILTER_CLASS(klass);

  GST_DEBUG_CATEGORY_INIT(gst_qiwarp_debug, "qiwarp", 0, "qiwarp real-time warp");

  gobject_class->set_property = gst_qiwarp_set_property;
  gobject_class->get_property = gst_qiwarp_get_property;
  gobject_class->finalize = gst_qiwarp_finalize;

  // One property per row of the tools' table: same name, help, bounds and default.
  const auto& table = platform::warp_setting_table();
  for (guint i = 0; i < table.size(); ++i) {
    const platform::WarpSettingInfo& row = table[i];
    const std::string def = platform::warp_setting_default(row.name);
    const char* nick = row.value_name ? row.value_name : row.name;
    const auto flags = GParamFlags(G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING);
    GParamSpec* spec = nullptr;
    switch (row.type) {
      case platform::WarpSettingInfo::Type::kString:
        spec = g_param_spec_string(row.name, nick, row.help, def.c_str(), flags);
        break;
      case platform::WarpSettingInfo::Type::kDouble:
        spec = g_param_spec_double(row.name, nick, row.help, row.min, row.max, g_ascii_strtod(def.c_str(), nullptr),
                                   flags);
        break;
      case platform::WarpSettingInfo::Type::kInt:
        spec = g_param_spec_int(row.name, nick, row.help, int(row.min), int(row.max),
                                int(g_ascii_strtoll(def.c_str(), nullptr, 10)), flags);
        break;
    }
    g_object_class_install_property(gobject_class, i + 1, spec);
  }

  const std::string caps_text = "video/x-raw, format=(string){ " + format_list() +
                                " }, width=(int)[ 1, max ], height=(int)[ 1, max ], framerate=(fraction)[ 0/1, max ]";
  GstCaps* caps = gst_caps_from_string(caps_text.c_str());
  gst_element_class_add_pad_template(element_class, gst_pad_template_new("sink", GST_PAD_SINK, GST_PAD_ALWAYS, caps));
  gst_element_class_add_pad_template(element_class, gst_pad_template_new("src", GST_PAD_SRC, GST_PAD_ALWAYS, caps));
  gst_caps_unref(caps);

  gst_element_class_set_static_metadata(
      element_class, "qiwarp real-time warp", "Filter/Effect/Video",
      "Lens undistortion, stereo rectification, projective warps and resizing with rt_resample's "
      "quasi-interpolating engine (formats natively, no conversion)",
      "qiwarp");

  trans_class->transform_caps = GST_DEBUG_FUNCPTR(gst_qiwarp_transform_caps);
  trans_class->accept_caps = GST_DEBUG_FUNCPTR(gst_qiwarp_accept_caps);
  trans_class->query = GST_DEBUG_FUNCPTR(gst_qiwarp_query);
  trans_class->start = GST_DEBUG_FUNCPTR(gst_qiwarp_start);
  trans_class->stop = GST_DEBUG_FUNCPTR(gst_qiwarp_stop);
  // The output is never the input: no passthrough, never in place.
  trans_class->passthrough_on_same_caps = FALSE;
  filter_class->set_info = GST_DEBUG_FUNCPTR(gst_qiwarp_set_info);
  filter_class->transform_frame = GST_DEBUG_FUNCPTR(gst_qiwarp_transform_frame);
}

static void gst_qiwarp_init(GstQiwarp* self) { self->priv = new GstQiwarpPrivate(); }

static gboolean plugin_init(GstPlugin* plugin) {
  return gst_element_register(plugin, "qiwarp", GST_RANK_NONE, GST_TYPE_QIWARP);
}

// The project has no license file yet, so the plugin says "unknown" rather than claim one.
#define PACKAGE "qiwarp"
GST_PLUGIN_DEFINE(GST_VERSION_MAJOR, GST_VERSION_MINOR, qiwarp,
                  "qiwarp: real-time quasi-interpolating warps (rt_resample engine)", plugin_init, QIWARP_VERSION,
                  GST_LICENSE_UNKNOWN, "qiwarp", "none")
