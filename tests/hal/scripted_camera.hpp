#pragma once
// A camera for tests of what sits above the backends: it follows the real state machine and
// pool rules and delivers `frames` frames, one per `period`, from its own thread (through the
// callback, or pop()). Each frame's pixels come from `fill`; every `lose_every`-th frame never
// arrives (a sequence gap, as on a lossy link); a frame finding no free buffer is dropped as
// pool_exhausted, as a real backend does.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <thread>

#include "lfr/hal/core/buffer_pool.hpp"
#include "lfr/hal/core/camera.hpp"
#include "lfr/hal/core/camera_state.hpp"
#include "lfr/hal/core/frame_queue.hpp"

namespace lfr::testing {

struct ScriptedCameraOptions {
  std::uint16_t sensor_id = 0;
  std::chrono::microseconds period{2000};
  std::uint32_t frames = 100;
  std::uint32_t lose_every = 0;  // 0: none lost
  bool triggered = true;         // trigger_id = frame number + 1; else 0
  // A camera breaking its contract: every n-th release_frame() is refused (wrong_state) and
  // that buffer stays lost. 0: none.
  std::uint32_t refuse_release_every = 0;
  std::int64_t device_time_offset_ns = 0;
  // Writes frame n's pixels.
  void (*fill)(std::uint32_t n, std::span<std::byte> data) = nullptr;
};

class ScriptedCamera final : public hal::Camera {
 public:
  explicit ScriptedCamera(const ScriptedCameraOptions& options) : options_(options) {}
  ~ScriptedCamera() override;

  expected<void, hal::Error> acquire() override;
  expected<void, hal::Error> configure(const hal::CameraConfig& config) override;
  expected<void, hal::Error> start() override;
  expected<hal::Frame, hal::Error> pop(Duration timeout) override;
  expected<void, hal::Error> release_frame(const hal::Frame& frame) override;
  expected<void, hal::Error> stop() override;
  expected<void, hal::Error> release() override;
  [[nodiscard]] hal::CameraState state() const noexcept override;
  [[nodiscard]] const hal::CameraStats& stats() const noexcept override { return stats_; }

  // True once every scripted frame was sent (delivered or dropped).
  [[nodiscard]] bool finished() const noexcept { return finished_.load(); }

 private:
  expected<void, hal::Error> advance(hal::CameraCall call);
  void run() noexcept;

  ScriptedCameraOptions options_;
  mutable std::mutex state_mutex_;
  hal::CameraState state_ = hal::CameraState::available;
  hal::CameraConfig config_;
  std::optional<hal::BufferPool> pool_;
  std::optional<hal::FrameQueue> queue_;
  hal::CameraStats stats_;
  std::atomic<std::uint32_t> releases_{0};
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> finished_{false};
};

}  // namespace lfr::testing
