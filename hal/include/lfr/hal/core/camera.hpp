#pragma once
// The one small interface every camera backend sits behind (modelled on libcamera's):
//
//   acquire -> configure -> start -> { pop (timed) or callback -> release_frame }* -> stop
//           -> [configure -> start ...] -> release
//
// A call in the wrong state is refused with Error::wrong_state (see camera_state.hpp).
// Buffers come from a pool sized by configure(); nothing is allocated between start() and
// stop(). Every frame the device sent, as far as the host can tell, ends completed or
// dropped with a reason: stats().frames.conserved() holds whenever the camera is stopped.

#include <cstddef>
#include <cstdint>
#include <span>

#include "lfr/hal/core/frame.hpp"
#include "lfr/hal/error.hpp"
#include "lfr/platform/clock.hpp"
#include "lfr/platform/counter.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/named_enum.hpp"

namespace lfr::hal {

enum class TriggerMode : std::uint8_t {
  free_running,  // the camera's own frame rate
  hardware,      // one exposure per edge on the trigger line (GPIO)
  software,      // one exposure per trigger command
};

struct Frame;

// Called on the backend's thread for every completed frame, instead of queueing it for pop().
// Must not block; the frame stays the consumer's until release_frame(). A plain function
// pointer and a context, so that nothing allocates.
using FrameCallback = void (*)(void* context, const Frame& frame);

struct CameraConfig {
  std::uint32_t width = 640;
  std::uint32_t height = 480;
  PixelFormat format = PixelFormat::mono8;
  double frame_rate_hz = 30.0;  // free-running rate; an upper bound when triggered
  TriggerMode trigger = TriggerMode::free_running;
  std::size_t buffers = 8;  // frames the consumer may hold at once plus those in flight
  std::uint16_t sensor_id = 0;
  FrameCallback on_frame = nullptr;  // null: frames wait for pop()
  void* on_frame_context = nullptr;
};

// A delivered frame: its description and its bytes (height rows of stride bytes), valid
// until release_frame().
struct Frame {
  FrameInfo info;
  std::span<const std::byte> data;
  std::size_t slot = 0;  // the pool buffer, for release_frame()
};

// Per camera: the frame accounting, and what the transport did to get there.
struct CameraStats {
  StreamStats frames;
  Counter missing_packets;  // packets that never arrived, resends included
  Counter resend_requests;  // resend requests the host sent
  Counter resent_packets;   // packets that arrived because of a resend
  Counter reconnects;       // times the device was lost and opened again
};

#define LFR_HAL_CAMERA_STATES(X)                 \
  X(available, "not held by this process")       \
  X(acquired, "held, not configured")            \
  X(configured, "configured, buffers allocated") \
  X(streaming, "started")
LFR_DECLARE_NAMED_ENUM(CameraState, std::uint8_t, LFR_HAL_CAMERA_STATES);

class Camera {
 public:
  Camera() = default;
  Camera(const Camera&) = delete;
  Camera& operator=(const Camera&) = delete;
  virtual ~Camera() = default;

  // Take exclusive control of the device (device_not_found, device_lost, io_error).
  virtual expected<void, Error> acquire() = 0;
  // Size, format, rate and trigger; allocates the buffer pool (invalid_configuration,
  // unsupported_format). Allowed when acquired or configured (not while streaming).
  virtual expected<void, Error> configure(const CameraConfig& config) = 0;
  virtual expected<void, Error> start() = 0;
  // The oldest completed frame, waiting up to `timeout` (Error::timeout); wrong_state when
  // not streaming or when frames go to a callback.
  virtual expected<Frame, Error> pop(Duration timeout) = 0;
  // Hands a frame's buffer back to the stream; wrong_state for a frame this camera did not
  // deliver, or one already handed back.
  virtual expected<void, Error> release_frame(const Frame& frame) = 0;
  // Stops the stream; frames not yet popped are released (they were completed). Fails only
  // with wrong_state, when not streaming: a streaming camera always stops.
  virtual expected<void, Error> stop() = 0;
  // Gives the device up (not while streaming).
  virtual expected<void, Error> release() = 0;

  [[nodiscard]] virtual CameraState state() const noexcept = 0;
  [[nodiscard]] virtual const CameraStats& stats() const noexcept = 0;
};

}  // namespace lfr::hal
