// The GigE backend in a build without Aravis: create() says so, nothing else is reachable.
#include "lfr/hal/gige/gige_camera.hpp"

namespace lfr::hal {

struct GigeCamera::Impl {};

expected<std::unique_ptr<GigeCamera>, Error> GigeCamera::create(const GigeCameraOptions&) {
  return unexpected(Error::backend_unavailable);
}
GigeCamera::GigeCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GigeCamera::~GigeCamera() = default;
expected<void, Error> GigeCamera::acquire() {
  return unexpected(Error::backend_unavailable);
}
expected<void, Error> GigeCamera::configure(const CameraConfig&) {
  return unexpected(Error::backend_unavailable);
}
expected<void, Error> GigeCamera::start() {
  return unexpected(Error::backend_unavailable);
}
expected<Frame, Error> GigeCamera::pop(Duration) {
  return unexpected(Error::backend_unavailable);
}
expected<void, Error> GigeCamera::release_frame(const Frame&) {
  return unexpected(Error::backend_unavailable);
}
expected<void, Error> GigeCamera::stop() {
  return unexpected(Error::backend_unavailable);
}
expected<void, Error> GigeCamera::release() {
  return unexpected(Error::backend_unavailable);
}
CameraState GigeCamera::state() const noexcept {
  return CameraState::available;
}
const CameraStats& GigeCamera::stats() const noexcept {
  static const CameraStats none;
  return none;
}

}  // namespace lfr::hal
