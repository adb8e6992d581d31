#include "platform/libcamera_cameras.h"

#include <cstdlib>
#include <stdexcept>
#include <string>

#ifdef QIWARP_HAVE_LIBCAMERA
#include <libcamera/camera.h>
#include <libcamera/camera_manager.h>
#endif

namespace platform {

bool have_libcamera() {
#ifdef QIWARP_HAVE_LIBCAMERA
  return true;
#else
  return false;
#endif
}

void quiet_libcamera_logs() { setenv("LIBCAMERA_LOG_LEVELS", "*:ERROR", 0); }

std::vector<std::string> list_libcamera_cameras() {
#ifdef QIWARP_HAVE_LIBCAMERA
  quiet_libcamera_logs();
  libcamera::CameraManager manager;
  if (int err = manager.start(); err < 0) {
    throw std::runtime_error("libcamera: CameraManager failed to start (error " +
                             std::to_string(err) + ")");
  }
  std::vector<std::string> ids;
  for (const auto& camera : manager.cameras()) ids.push_back(camera->id());
  manager.stop();
  return ids;
#else
  throw std::runtime_error("this build has no libcamera support (libcamera-dev was not found)");
#endif
}

}  // namespace platform
