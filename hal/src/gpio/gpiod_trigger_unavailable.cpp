// The GPIO trigger in a build without libgpiod: create() says so, nothing else is reachable.
#include "lfr/hal/gpio/gpiod_trigger.hpp"

namespace lfr::hal {

struct GpiodTrigger::Impl {
  TriggerStats stats;
};

expected<std::unique_ptr<GpiodTrigger>, Error> GpiodTrigger::create(const std::string&,
                                                                    const TriggerConfig&) {
  return unexpected(Error::backend_unavailable);
}
GpiodTrigger::GpiodTrigger(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GpiodTrigger::~GpiodTrigger() = default;
expected<std::uint32_t, Error> GpiodTrigger::fire() {
  return unexpected(Error::backend_unavailable);
}
expected<StrobeEvent, Error> GpiodTrigger::wait_strobe(Duration) {
  return unexpected(Error::backend_unavailable);
}
const TriggerStats& GpiodTrigger::stats() const noexcept {
  return impl_->stats;
}

}  // namespace lfr::hal
