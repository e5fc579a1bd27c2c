#pragma once
// The camera state machine shared by every backend: which call is allowed in which state,
// and where it leads. Backends ask before acting, so the rules live in one table.

#include <cstdint>

#include "lfr/hal/camera.hpp"

namespace lfr::hal {

enum class CameraCall : std::uint8_t {
  acquire,
  configure,
  start,
  pop,
  release_frame,
  stop,
  release,
};

// The state `call` leads to from `state`, or wrong_state.
[[nodiscard]] expected<CameraState, Error> transition(CameraState state, CameraCall call) noexcept;

[[nodiscard]] const char* name(CameraState state) noexcept;
[[nodiscard]] const char* name(CameraCall call) noexcept;

}  // namespace lfr::hal
