#include "lfr/hal/camera_state.hpp"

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

const char* name(CameraState state) noexcept {
  switch (state) {
    case CameraState::available:
      return "available";
    case CameraState::acquired:
      return "acquired";
    case CameraState::configured:
      return "configured";
    case CameraState::streaming:
      return "streaming";
  }
  return "unknown";
}

const char* name(CameraCall call) noexcept {
  switch (call) {
    case CameraCall::acquire:
      return "acquire";
    case CameraCall::configure:
      return "configure";
    case CameraCall::start:
      return "start";
    case CameraCall::pop:
      return "pop";
    case CameraCall::release_frame:
      return "release_frame";
    case CameraCall::stop:
      return "stop";
    case CameraCall::release:
      return "release";
  }
  return "unknown";
}

}  // namespace lfr::hal
