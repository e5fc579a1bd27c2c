#pragma once
// A telemetry counter: lock-free, allocation-free, safe to bump from any thread. Relaxed
// ordering: counters are for observation, never for synchronisation.

#include <atomic>
#include <cstdint>

namespace lfr {

class Counter {
 public:
  void add(std::uint64_t n = 1) noexcept { value_.fetch_add(n, std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t value() const noexcept {
    return value_.load(std::memory_order_relaxed);
  }
  void reset() noexcept { value_.store(0, std::memory_order_relaxed); }

 private:
  std::atomic<std::uint64_t> value_{0};
};

}  // namespace lfr
