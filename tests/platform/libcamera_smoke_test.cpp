// libcamera is really linked: its CameraManager starts and enumerates (this machine has no camera,
// so any answer but a crash or a throw is valid; on a board the list holds the sensor).
#include <doctest/doctest.h>

#include <cstdio>

#include "platform/libcamera_cameras.h"

TEST_CASE("libcamera CameraManager starts and enumerates cameras") {
  REQUIRE(platform::have_libcamera());
  std::vector<std::string> ids;
  CHECK_NOTHROW(ids = platform::list_libcamera_cameras());
  std::printf("libcamera cameras: %zu\n", ids.size());
  for (const auto& id : ids) CHECK(!id.empty());
}
