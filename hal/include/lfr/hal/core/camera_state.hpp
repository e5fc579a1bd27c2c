#pragma once
// The camera state machine shared by every backend: which call is allowed in which state,
// and where it leads. Backends ask before acting, so the rules live in one table.

#include <cstdint>

#include "lfr/hal/core/camera.hpp"

namespace lfr::hal {

#define LFR_HAL_CAMERA_CALLS(X)                               \
  X(acquire, "take exclusive control of the device")          \
  X(configure, "set format, size, trigger; allocate buffers") \
  X(start, "start streaming")                                 \
  X(pop, "take the next frame")                               \
  X(release_frame, "give a frame's buffer back")              \
  X(stop, "stop streaming")                                   \
  X(release, "give the device up")
LFR_DECLARE_NAMED_ENUM(CameraCall, std::uint8_t, LFR_HAL_CAMERA_CALLS);

// The state `call` leads to from `state`, or wrong_state.
[[nodiscard]] expected<CameraState, Error> transition(CameraState state, CameraCall call) noexcept;

}  // namespace lfr::hal
