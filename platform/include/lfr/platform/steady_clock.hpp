#pragma once
// The real clock: CLOCK_MONOTONIC through std::chrono::steady_clock.

#include "lfr/platform/clock.hpp"

namespace lfr {

class SteadyClock final : public Clock {
 public:
  [[nodiscard]] Timestamp now() const noexcept override;
};

}  // namespace lfr
