// Built without umockdev (LFR_WITH_UMOCKDEV=OFF): there is nothing to emulate the device with.
#include "lfr/hal/sim/emulated_tof_device.hpp"

namespace lfr::hal {

struct EmulatedTofDevice::Impl {};

expected<EmulatedTofDevice, Error> EmulatedTofDevice::create(std::uint16_t /*width*/,
                                                             std::uint16_t /*height*/,
                                                             std::chrono::microseconds /*period*/) {
  return unexpected(Error::backend_unavailable);
}
expected<EmulatedTofDevice, Error> EmulatedTofDevice::create(std::uint16_t /*width*/,
                                                             std::uint16_t /*height*/,
                                                             const EmulatedTofOptions& /*o*/) {
  return unexpected(Error::backend_unavailable);
}

EmulatedTofDevice::EmulatedTofDevice(std::unique_ptr<Impl> impl) noexcept
    : impl_(std::move(impl)) {}
EmulatedTofDevice::EmulatedTofDevice(EmulatedTofDevice&&) noexcept = default;
EmulatedTofDevice& EmulatedTofDevice::operator=(EmulatedTofDevice&&) noexcept = default;
EmulatedTofDevice::~EmulatedTofDevice() = default;

// No device can exist, so none of these is ever called on one.
void EmulatedTofDevice::truncate_next() {}
void EmulatedTofDevice::corrupt_next() {}
void EmulatedTofDevice::wrong_magic_next() {}
void EmulatedTofDevice::skip_sequences(std::uint32_t /*n*/) {}
void EmulatedTofDevice::unplug() {}
void EmulatedTofDevice::plug() {}
bool EmulatedTofDevice::trigger(std::uint32_t /*trigger_id*/) {
  return false;
}
std::uint64_t EmulatedTofDevice::frames_sent() const {
  return 0;
}

}  // namespace lfr::hal
