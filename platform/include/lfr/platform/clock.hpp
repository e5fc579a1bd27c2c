#pragma once
// All timing in lfr goes through Clock, so that tests and the HIL runner can replace real
// time with a SimulatedClock and every deadline decision becomes reproducible.

#include <chrono>
#include <cstdint>

namespace lfr {

using Duration = std::chrono::nanoseconds;

class Clock {
 public:
  using duration = Duration;
  using time_point = std::chrono::time_point<Clock, Duration>;

  Clock() = default;
  Clock(const Clock&) = delete;
  Clock& operator=(const Clock&) = delete;
  virtual ~Clock() = default;

  // Monotonic: never goes backwards. Must be callable from any thread, without allocating.
  [[nodiscard]] virtual time_point now() const noexcept = 0;
};

using Timestamp = Clock::time_point;

[[nodiscard]] constexpr std::int64_t to_ns(Timestamp t) noexcept {
  return t.time_since_epoch().count();
}
[[nodiscard]] constexpr Timestamp from_ns(std::int64_t ns) noexcept {
  return Timestamp(Duration(ns));
}

}  // namespace lfr
