#include "platform/libcamera_source.h"

#include "platform/libcamera_cameras.h"

#ifdef QIWARP_HAVE_LIBCAMERA
#include <libcamera/camera.h>
#include <libcamera/camera_manager.h>
#include <libcamera/formats.h>
#include <libcamera/framebuffer_allocator.h>
#include <libcamera/request.h>
#include <libcamera/stream.h>
#include <libcamera/version.h>
#include <sys/mman.h>

#include <array>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#endif

#include <cstdio>

namespace platform {

#ifdef QIWARP_HAVE_LIBCAMERA

namespace lc = libcamera;

namespace {
// libcamera names formats by DRM fourcc, which counts bytes from the least significant end:
// formats::RGB888 is B,G,R in memory (our BGR24) and formats::BGR888 is R,G,B (our RGB24).
std::optional<lc::PixelFormat> to_libcamera(PixelFormat f) {
  switch (f) {
    case PixelFormat::kRGB24: return lc::formats::BGR888;
    case PixelFormat::kBGR24: return lc::formats::RGB888;
    case PixelFormat::kYUYV: return lc::formats::YUYV;
    case PixelFormat::kNV12: return lc::formats::NV12;
    case PixelFormat::kI420: return lc::formats::YUV420;
    case PixelFormat::kGREY: return lc::formats::R8;
    case PixelFormat::kMJPEG: return lc::formats::MJPEG;
    case PixelFormat::kYUV444:
    case PixelFormat::kGREY16: return std::nullopt;
  }
  return std::nullopt;
}

std::optional<PixelFormat> from_libcamera(const lc::PixelFormat& f) {
  for (PixelFormat p : {PixelFormat::kRGB24, PixelFormat::kBGR24, PixelFormat::kYUYV, PixelFormat::kNV12,
                        PixelFormat::kI420, PixelFormat::kGREY, PixelFormat::kMJPEG})
    if (to_libcamera(p) == f) return p;
  return std::nullopt;
}
}  // namespace

struct LibcameraSource::State {
  std::string id;
  SourceRequest request;
  std::unique_ptr<lc::CameraManager> manager;
  std::shared_ptr<lc::Camera> camera;
  bool acquired = false, running = false;
  std::unique_ptr<lc::CameraConfiguration> config;
  lc::Stream* stream = nullptr;
  std::unique_ptr<lc::FrameBufferAllocator> allocator;
  std::vector<std::unique_ptr<lc::Request>> requests;
  struct Mapping {
    void* base = nullptr;
    size_t length = 0;
  };
  std::map<int, Mapping> mappings;  // dmabuf fd -> mapping (planes often share one fd)
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<lc::Request*> completed;  // capacity = requests.size(), never grows
  PixelFormat format = PixelFormat::kRGB24;
  Size size;
  size_t stride = 0;
  std::string notes;

  void on_complete(lc::Request* r) {
    if (r->status() == lc::Request::RequestCancelled) return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      completed.push_back(r);
    }
    cv.notify_one();
  }

  void teardown() {
    if (running && camera) camera->stop();
    running = false;
    if (camera) camera->requestCompleted.disconnect(this, &State::on_complete);
    for (auto& [fd, m] : mappings)
      if (m.base) munmap(m.base, m.length);
    mappings.clear();
    requests.clear();
    allocator.reset();
    if (acquired && camera) camera->release();
    acquired = false;
    camera.reset();
    if (manager) manager->stop();
    manager.reset();
  }
};

LibcameraSource::LibcameraSource(std::string id, SourceRequest request) : state_(std::make_unique<State>()) {
  state_->id = std::move(id);
  state_->request = request;
}

LibcameraSource::~LibcameraSource() { stop(); }

bool LibcameraSource::configured() const { return state_->allocator != nullptr; }

void LibcameraSource::start() {
  State& s = *state_;
  if (!s.allocator) configure();
  try {
    s.camera->requestCompleted.connect(&s, &State::on_complete);
    if (s.camera->start() < 0) throw SourceError(SourceErrorKind::kIo, "libcamera: camera start() failed");
    s.running = true;
    for (auto& r : s.requests)
      if (s.camera->queueRequest(r.get()) < 0) throw SourceError(SourceErrorKind::kIo, "libcamera: queueRequest failed");
  } catch (...) {
    s.teardown();
    throw;
  }
}

void LibcameraSource::configure() {
  State& s = *state_;
  s.teardown();
  s.notes.clear();
  quiet_libcamera_logs();
  s.manager = std::make_unique<lc::CameraManager>();
  if (int err = s.manager->start(); err < 0)
    throw SourceError(SourceErrorKind::kIo, "libcamera: CameraManager failed to start (error " + std::to_string(err) + ")");
  const auto cameras = s.manager->cameras();
  if (cameras.empty()) {
    s.teardown();
    throw SourceError(SourceErrorKind::kNoDevice,
                      "libcamera: no camera found (the CameraManager started and enumerated none; "
                      "on a Raspberry Pi check the sensor cable and dtoverlay, elsewhere use v4l2: or synthetic)");
  }
  s.camera = s.id.empty() ? cameras.front() : s.manager->get(s.id);
  if (!s.camera) {
    std::string have;
    for (const auto& c : cameras) have += " " + c->id();
    s.teardown();
    throw SourceError(SourceErrorKind::kNoDevice, "libcamera: no camera '" + s.id + "' (cameras:" + have + ")");
  }
  try {
    if (s.camera->acquire() < 0)
      throw SourceError(SourceErrorKind::kBusy, "libcamera: camera " + s.camera->id() + " is in use by another program");
    s.acquired = true;
    // Viewfinder: the ISP's processed output (RGB/YUV), never raw Bayer. 0.0.x takes a StreamRoles
    // vector; later releases take a Span<const StreamRole>.
#if LIBCAMERA_VERSION_MAJOR == 0 && LIBCAMERA_VERSION_MINOR == 0
    const lc::StreamRoles roles{lc::StreamRole::Viewfinder};
#else
    const std::array<lc::StreamRole, 1> roles{lc::StreamRole::Viewfinder};
#endif
    s.config = s.camera->generateConfiguration(roles);
    if (!s.config || s.config->empty())
      throw SourceError(SourceErrorKind::kUnsupported, "libcamera: the camera has no viewfinder configuration");
    lc::StreamConfiguration& cfg = s.config->at(0);
    const PixelFormat wanted = s.request.format.value_or(PixelFormat::kRGB24);
    if (auto f = to_libcamera(wanted)) cfg.pixelFormat = *f;
    if (s.request.size.width > 0) cfg.size = {unsigned(s.request.size.width), unsigned(s.request.size.height)};
    cfg.bufferCount = unsigned(std::max(2, s.request.buffers));
    const auto status = s.config->validate();
    if (status == lc::CameraConfiguration::Invalid)
      throw SourceError(SourceErrorKind::kUnsupported, "libcamera: the camera rejects every configuration close to the request");
    const auto got = from_libcamera(cfg.pixelFormat);
    if (!got)
      throw SourceError(SourceErrorKind::kUnsupported, "libcamera: the camera offers " + cfg.pixelFormat.toString() +
                                                           ", which rt-camera cannot read");
    if (*got != wanted)
      s.notes += std::string("requested ") + pixel_format_name(wanted) + ", the camera gives " + pixel_format_name(*got) + "; ";
    if (s.request.size.width > 0 && (int(cfg.size.width) != s.request.size.width || int(cfg.size.height) != s.request.size.height))
      s.notes += "requested " + to_string(s.request.size) + ", the camera gives " + cfg.size.toString() + "; ";
    if (!s.notes.empty()) s.notes.resize(s.notes.size() - 2);
    if (s.camera->configure(s.config.get()) < 0)
      throw SourceError(SourceErrorKind::kIo, "libcamera: configure() failed");
    s.format = *got;
    s.size = {int(cfg.size.width), int(cfg.size.height)};
    s.stride = cfg.stride;
    s.stream = cfg.stream();
    s.allocator = std::make_unique<lc::FrameBufferAllocator>(s.camera);
    if (s.allocator->allocate(s.stream) < 0)
      throw SourceError(SourceErrorKind::kIo, "libcamera: cannot allocate frame buffers");
    for (const auto& buffer : s.allocator->buffers(s.stream)) {
      // Map every dmabuf once, covering all planes that live in it.
      for (const auto& plane : buffer->planes()) {
        const int fd = plane.fd.get();
        size_t end = size_t(plane.offset) + plane.length;
        auto& m = s.mappings[fd];
        m.length = std::max(m.length, end);
      }
      auto request = s.camera->createRequest(s.requests.size());
      if (!request || request->addBuffer(s.stream, buffer.get()) < 0)
        throw SourceError(SourceErrorKind::kIo, "libcamera: cannot create a capture request");
      s.requests.push_back(std::move(request));
    }
    for (auto& [fd, m] : s.mappings) {
      m.base = mmap(nullptr, m.length, PROT_READ, MAP_SHARED, fd, 0);
      if (m.base == MAP_FAILED) {
        m.base = nullptr;
        throw SourceError(SourceErrorKind::kIo, "libcamera: cannot mmap a dmabuf plane");
      }
    }
    s.completed.reserve(s.requests.size());
  } catch (...) {
    s.teardown();
    throw;
  }
}

AcquireStatus LibcameraSource::acquire(Frame& frame, int timeout_ms) {
  State& s = *state_;
  lc::Request* r = nullptr;
  {
    std::unique_lock<std::mutex> lock(s.mutex);
    if (!s.cv.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] { return !s.completed.empty(); }))
      return AcquireStatus::kTimeout;
    r = s.completed.front();
    s.completed.erase(s.completed.begin());
  }
  const lc::FrameBuffer* buffer = r->buffers().begin()->second;
  const auto& planes = buffer->planes();
  frame = Frame{};
  frame.format = s.format;
  frame.width = s.size.width;
  frame.height = s.size.height;
  for (size_t i = 0; i < planes.size() && i < 3; ++i) {
    const auto& m = s.mappings.at(planes[i].fd.get());
    frame.plane[i] = static_cast<const uint8_t*>(m.base) + planes[i].offset;
    frame.stride[i] = i == 0 ? s.stride : (s.format == PixelFormat::kNV12 ? s.stride : s.stride / 2);
  }
  if (planes.size() == 1 && (s.format == PixelFormat::kNV12 || s.format == PixelFormat::kI420)) {
    frame.plane[1] = frame.plane[0] + s.stride * size_t(s.size.height);
    frame.stride[1] = s.format == PixelFormat::kNV12 ? s.stride : s.stride / 2;
    if (s.format == PixelFormat::kI420) {
      frame.plane[2] = frame.plane[1] + frame.stride[1] * size_t((s.size.height + 1) / 2);
      frame.stride[2] = frame.stride[1];
    }
  }
  const auto& md = buffer->metadata();
  frame.bytes_used = md.planes().empty() ? planes[0].length : md.planes()[0].bytesused;
  frame.sequence = md.sequence;
  frame.capture_ns = int64_t(md.timestamp);  // CLOCK_MONOTONIC (sensor start of exposure)
  if (frame.capture_ns <= 0) frame.capture_ns = monotonic_ns();
  frame.buffer_index = int(r->cookie());
  return AcquireStatus::kFrame;
}

void LibcameraSource::release(const Frame& frame) {
  State& s = *state_;
  if (!s.running || frame.buffer_index < 0 || size_t(frame.buffer_index) >= s.requests.size()) return;
  lc::Request* r = s.requests[size_t(frame.buffer_index)].get();
  r->reuse(lc::Request::ReuseBuffers);
  s.camera->queueRequest(r);
}

void LibcameraSource::stop() {
  if (state_) state_->teardown();
}

PixelFormat LibcameraSource::format() const { return state_->format; }
Size LibcameraSource::size() const { return state_->size; }
std::string LibcameraSource::notes() const { return state_->notes; }
std::string LibcameraSource::describe() const {
  const State& s = *state_;
  return "libcamera:" + (s.camera ? s.camera->id() : s.id) + " " + to_string(s.size) + " " +
         pixel_format_name(s.format) + ", viewfinder, " + std::to_string(s.requests.size()) + " requests";
}

#else  // no libcamera in this build

struct LibcameraSource::State {
  SourceRequest request;
};
LibcameraSource::LibcameraSource(std::string, SourceRequest request) : state_(std::make_unique<State>()) {
  state_->request = request;
}
LibcameraSource::~LibcameraSource() = default;
void LibcameraSource::configure() { start(); }
bool LibcameraSource::configured() const { return false; }
void LibcameraSource::start() {
  throw SourceError(SourceErrorKind::kNoDevice, "this build has no libcamera support (libcamera-dev was not found)");
}
AcquireStatus LibcameraSource::acquire(Frame&, int) { return AcquireStatus::kEnd; }
void LibcameraSource::release(const Frame&) {}
void LibcameraSource::stop() {}
PixelFormat LibcameraSource::format() const { return PixelFormat::kRGB24; }
Size LibcameraSource::size() const { return {}; }
std::string LibcameraSource::notes() const { return {}; }
std::string LibcameraSource::describe() const { return "libcamera (not built)"; }

#endif

}  // namespace platform
