#pragma once
// A frame's deadline: an absolute point on a Clock. Stages ask it how much budget is left
// before starting work that may not fit.

#include "lfr/platform/clock.hpp"

namespace lfr {

class Deadline {
 public:
  constexpr explicit Deadline(Timestamp at) noexcept : at_(at) {}
  [[nodiscard]] static Deadline after(const Clock& clock, Duration budget) noexcept {
    return Deadline(clock.now() + budget);
  }

  [[nodiscard]] constexpr Timestamp at() const noexcept { return at_; }
  // Zero once passed, never negative.
  [[nodiscard]] Duration remaining(const Clock& clock) const noexcept {
    const Duration left = at_ - clock.now();
    return left > Duration::zero() ? left : Duration::zero();
  }
  [[nodiscard]] bool expired(const Clock& clock) const noexcept { return clock.now() >= at_; }
  // True when `cost` still fits before the deadline.
  [[nodiscard]] bool allows(const Clock& clock, Duration cost) const noexcept {
    return clock.now() + cost <= at_;
  }

 private:
  Timestamp at_;
};

}  // namespace lfr
