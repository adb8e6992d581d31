// Cameras that libcamera can see on this machine.
#pragma once

#include <string>
#include <vector>

namespace platform {

// True when this build has the libcamera source (libcamera-dev was found at configure time).
bool have_libcamera();

// libcamera logs INFO/WARN lines (e.g. "No IPA found") to stderr by default; unless the user set
// LIBCAMERA_LOG_LEVELS, only errors are shown. Call before creating a CameraManager.
void quiet_libcamera_logs();

// Starts a libcamera CameraManager and returns the id of every camera it enumerates (empty on a
// machine without cameras). Throws std::runtime_error when the manager cannot start or when the
// build has no libcamera.
std::vector<std::string> list_libcamera_cameras();

}  // namespace platform
