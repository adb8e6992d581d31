// The source interface every capture backend implements (V4L2, libcamera, synthetic, files).
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "platform/frame.h"
#include "platform/pixel_format.h"

namespace platform {

// Why a source failed; the command line maps these to messages and exit codes.
enum class SourceErrorKind {
  kNoDevice,     // the device / file does not exist
  kBusy,         // another process streams from it
  kUnsupported,  // no format, size or rate the device offers can be used
  kVanished,     // the device went away mid-stream (ENODEV)
  kStuck,        // no frame within the timeout
  kIo,           // any other system or driver error
};

class SourceError : public std::runtime_error {
 public:
  SourceError(SourceErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  SourceErrorKind kind() const { return kind_; }

 private:
  SourceErrorKind kind_;
};

// What the caller asks for; every field is optional (0 / unset = the source's default).
struct SourceRequest {
  Size size;                         // 0x0: the device's current / the source's default
  double fps = 0;                    // 0: device default; synthetic: unpaced
  std::optional<PixelFormat> format; // unset: RGB24 when offered, else the nearest the device has
  int buffers = 4;                   // driver buffers (V4L2, libcamera)
  // File sources: the largest image or Y4M frame accepted, in pixels (checked before allocating);
  // platform::kDefaultMaxPixels (image_file.h).
  long long max_pixels = 200000000;
};

enum class AcquireStatus { kFrame, kTimeout, kEnd };

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Cameras: opens, negotiates and allocates buffers without streaming yet, so everything
  // downstream can be prepared before the first frame is captured (frames captured during a long
  // preparation would otherwise overflow the driver's queue). Afterwards configured() is true and
  // format()/size() are valid. Other sources do nothing here and everything in start().
  virtual void configure() {}
  virtual bool configured() const { return false; }
  // Opens and configures when configure() was not called (negotiation happens there; notes() says
  // what was adjusted), then starts streaming. Throws SourceError.
  virtual void start() = 0;
  // Waits up to timeout_ms for the next frame. kEnd: a finite source is exhausted. Throws
  // SourceError (e.g. kVanished). Frames must be released before the next acquire(), unless the
  // source says it can hold more (holdable_frames()).
  virtual AcquireStatus acquire(Frame& frame, int timeout_ms) = 0;
  virtual void release(const Frame& frame) = 0;
  // Stops streaming and returns every buffer; safe to call twice and after errors.
  virtual void stop() = 0;
  // Negotiated format and size (valid after start()).
  virtual PixelFormat format() const = 0;
  virtual Size size() const = 0;
  // One line: what this source is and what it negotiated, e.g.
  // "v4l2:/dev/video0 (vivid) 640x480 YUYV 30.0 fps, 4 mmap buffers, DMABUF export".
  virtual std::string describe() const = 0;
  // Live sources (cameras, paced synthetic/file sources) run at their own rate and the pipeline drops
  // the oldest pending frame when processing falls behind. Unpaced synthetic/file sources are
  // pulled: capture waits for a free slot, so nothing is dropped and they run at processing speed.
  virtual bool live() const { return true; }
  // How many acquired frames may be held unreleased at once (each stays valid until released), with
  // release() called from another thread than acquire() (serialized among themselves by the
  // caller). 0: every frame must be released before the next acquire(); the pipeline then copies
  // frames out of the source instead of handing its buffers to the engine.
  virtual int holdable_frames() const { return 0; }
  // Adjustments made while negotiating (requested MJPEG, using YUYV; ...), empty when none.
  virtual std::string notes() const { return {}; }
};

}  // namespace platform
