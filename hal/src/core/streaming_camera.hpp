#pragma once
// The part every streaming camera backend (GigE, USB ToF) shares: its state behind the state
// machine, configuration, accounting and the queue behind pop(), the clock it stamps frames
// with, and the reconnect loop's backoff. A backend's Impl derives from StreamingCamera and
// adds its device, its buffers and its thread; the calls that are the same everywhere
// (advance, pop, state, stats) are written here once.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

#include "lfr/hal/core/camera.hpp"
#include "lfr/hal/core/camera_state.hpp"
#include "lfr/hal/core/frame_queue.hpp"
#include "lfr/platform/steady_clock.hpp"

namespace lfr::hal::detail {

struct StreamingCamera {
  SteadyClock steady;
  const Clock* clock = &steady;  // the options' clock, else steady
  // Read by release_frame() on whatever thread the consumer uses (a callback: the backend's).
  std::atomic<CameraState> state{CameraState::available};
  CameraConfig config;
  CameraStats stats;
  std::optional<FrameQueue> queue;

  StreamingCamera() = default;
  StreamingCamera(const StreamingCamera&) = delete;
  StreamingCamera& operator=(const StreamingCamera&) = delete;

  void use_clock(const Clock* given) noexcept { clock = given != nullptr ? given : &steady; }

  // Whether `call` is allowed now (wrong_state if not); the caller moves `state` on after
  // the call's work succeeded.
  [[nodiscard]] expected<void, Error> advance(CameraCall call) const {
    if (auto next = transition(state.load(), call); !next) {
      return unexpected(next.error());
    }
    return {};
  }

  // The next completed frame, for a consumer without a callback.
  [[nodiscard]] expected<Frame, Error> pop(Duration timeout) {
    if (auto ok = advance(CameraCall::pop); !ok) {
      return unexpected(ok.error());
    }
    if (config.on_frame != nullptr) {
      return unexpected(Error::wrong_state);
    }
    return queue->pop(timeout);
  }
};

// The backoff options every backend has: a positive first wait, a last one no shorter.
[[nodiscard]] inline bool valid_backoff(std::chrono::milliseconds min,
                                        std::chrono::milliseconds max) noexcept {
  return min.count() > 0 && max >= min;
}

// Tries `attempt()` until it succeeds (true) or `running` turns false (false), waiting
// min, 2 min, 4 min, ... up to max between tries. The reconnect loop of every backend.
template <class Attempt>
bool retry_with_backoff(const std::atomic<bool>& running, std::chrono::milliseconds min,
                        std::chrono::milliseconds max, Attempt&& attempt) {
  auto backoff = min;
  while (running.load()) {
    if (attempt()) {
      return true;
    }
    if (!running.load()) {
      break;
    }
    std::this_thread::sleep_for(backoff);
    backoff = std::min(backoff * 2, max);
  }
  return false;
}

}  // namespace lfr::hal::detail
