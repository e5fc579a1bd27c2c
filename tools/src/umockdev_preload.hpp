#pragma once
// The emulated USB ToF camera (hal::EmulatedTofDevice) answers its device node's ioctls only
// in a process that runs with umockdev's preload library, which has to be loaded before the
// program starts. A command that needs it (lfr hil with camera.tof = "usb") runs itself again
// with the library preloaded, as umockdev-wrapper would, once.
#include <string>

#include "lfr/platform/expected.hpp"

namespace lfr::tools {

// Whether umockdev's preload library is loaded into this process.
[[nodiscard]] bool umockdev_preloaded();

// Replaces this process by the same program and arguments with umockdev's preload library
// added to LD_PRELOAD. Returns only when it cannot (the reason), or when this process is
// already such a re-run (an empty success: the library could not be loaded, and the
// emulated device will say so).
expected<void, std::string> rerun_with_umockdev_preload();

}  // namespace lfr::tools
