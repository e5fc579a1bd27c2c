#include "lfr/platform/simulated_clock.hpp"

namespace lfr {

expected<void, Error> SimulatedClock::advance(Duration step) noexcept {
  if (step < Duration::zero()) {
    return unexpected(Error::invalid_argument);
  }
  ns_.fetch_add(step.count(), std::memory_order_acq_rel);
  return {};
}

expected<void, Error> SimulatedClock::set(Timestamp t) noexcept {
  std::int64_t current = ns_.load(std::memory_order_acquire);
  do {
    if (to_ns(t) < current) {
      return unexpected(Error::invalid_argument);
    }
  } while (!ns_.compare_exchange_weak(current, to_ns(t), std::memory_order_acq_rel));
  return {};
}

}  // namespace lfr
