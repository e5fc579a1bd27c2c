#pragma once
// A clock that only moves when told to: tests and the HIL runner advance it by hand, so a
// "deadline missed" path can be exercised deterministically. Thread-safe.

#include <atomic>
#include <cstdint>

#include "lfr/platform/clock.hpp"
#include "lfr/platform/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr {

class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(Timestamp start = Timestamp{}) noexcept : ns_(to_ns(start)) {}

  [[nodiscard]] Timestamp now() const noexcept override {
    return from_ns(ns_.load(std::memory_order_acquire));
  }

  // Negative steps would break monotonicity and are refused.
  expected<void, Error> advance(Duration step) noexcept;
  // Jumps forward to `t`; an earlier `t` is refused for the same reason.
  expected<void, Error> set(Timestamp t) noexcept;

 private:
  std::atomic<std::int64_t> ns_;
};

}  // namespace lfr
