// The USB ToF camera in a build without libusb: create() says so, nothing else is reachable.
#include "lfr/hal/tof/usb_tof_camera.hpp"

namespace lfr::hal {

struct UsbTofCamera::Impl {
  CameraStats stats;
};

expected<std::unique_ptr<UsbTofCamera>, Error> UsbTofCamera::create(const UsbTofOptions&) {
  return unexpected(Error::backend_unavailable);
}
UsbTofCamera::UsbTofCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UsbTofCamera::~UsbTofCamera() = default;
expected<void, Error> UsbTofCamera::acquire() {
  return unexpected(Error::backend_unavailable);
}
expected<void, Error> UsbTofCamera::configure(const CameraConfig&) {
  return unexpected(Error::backend_unavailable);
}
expected<void, Error> UsbTofCamera::start() {
  return unexpected(Error::backend_unavailable);
}
expected<Frame, Error> UsbTofCamera::pop(Duration) {
  return unexpected(Error::backend_unavailable);
}
expected<void, Error> UsbTofCamera::release_frame(const Frame&) {
  return unexpected(Error::backend_unavailable);
}
expected<void, Error> UsbTofCamera::stop() {
  return unexpected(Error::backend_unavailable);
}
expected<void, Error> UsbTofCamera::release() {
  return unexpected(Error::backend_unavailable);
}
CameraState UsbTofCamera::state() const noexcept {
  return CameraState::available;
}
const CameraStats& UsbTofCamera::stats() const noexcept {
  return impl_->stats;
}
TofFrameImages UsbTofCamera::images(const Frame&) const noexcept {
  return {};
}

}  // namespace lfr::hal
