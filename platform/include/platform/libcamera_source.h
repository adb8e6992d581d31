// libcamera capture source (built when libcamera-dev is present): CameraManager, a viewfinder
// stream (processed RGB/YUV, never raw Bayer), FrameBufferAllocator, a request queue that recycles
// completed requests, and the dmabuf planes mmap'ed once. Without a camera start() throws a clear
// SourceError(kNoDevice).
#pragma once

#include <memory>
#include <string>

#include "platform/frame_source.h"

namespace platform {

class LibcameraSource : public FrameSource {
 public:
  // id: a camera id as --list-devices prints it, or empty for the first camera.
  LibcameraSource(std::string id, SourceRequest request);
  ~LibcameraSource() override;
  void configure() override;
  bool configured() const override;
  void start() override;
  AcquireStatus acquire(Frame& frame, int timeout_ms) override;
  void release(const Frame& frame) override;
  void stop() override;
  PixelFormat format() const override;
  Size size() const override;
  std::string describe() const override;
  std::string notes() const override;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace platform
