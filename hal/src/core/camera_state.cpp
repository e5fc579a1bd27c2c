#include "lfr/hal/core/camera_state.hpp"

namespace lfr::hal {

expected<CameraState, Error> transition(CameraState state, CameraCall call) noexcept {
  using S = CameraState;
  switch (call) {
    case CameraCall::acquire:
      if (state == S::available) {
        return S::acquired;
      }
      break;
    case CameraCall::configure:
      // Reconfiguring a configured camera is allowed; a streaming one must stop first.
      if (state == S::acquired || state == S::configured) {
        return S::configured;
      }
      break;
    case CameraCall::start:
      if (state == S::configured) {
        return S::streaming;
      }
      break;
    case CameraCall::pop:
      if (state == S::streaming) {
        return S::streaming;
      }
      break;
    case CameraCall::release_frame:
      // A consumer may hand back a frame it still held when the stream was stopped.
      if (state == S::streaming || state == S::configured) {
        return state;
      }
      break;
    case CameraCall::stop:
      if (state == S::streaming) {
        return S::configured;
      }
      break;
    case CameraCall::release:
      if (state == S::acquired || state == S::configured) {
        return S::available;
      }
      break;
  }
  return unexpected(Error::wrong_state);
}

LFR_DEFINE_NAMED_ENUM(CameraState, LFR_HAL_CAMERA_STATES)
LFR_DEFINE_NAMED_ENUM(CameraCall, LFR_HAL_CAMERA_CALLS)

}  // namespace lfr::hal
