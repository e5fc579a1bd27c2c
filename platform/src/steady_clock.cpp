#include "lfr/platform/steady_clock.hpp"

#include <chrono>

namespace lfr {

Timestamp SteadyClock::now() const noexcept {
  const auto since_boot = std::chrono::steady_clock::now().time_since_epoch();
  return Timestamp(std::chrono::duration_cast<Duration>(since_boot));
}

}  // namespace lfr
