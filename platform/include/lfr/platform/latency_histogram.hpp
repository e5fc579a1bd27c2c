#pragma once
// LatencyHistogram: fixed, log-linear buckets over the whole uint64 nanosecond range
// (16 linear sub-buckets per power of two, as in HdrHistogram), so record() is a few
// atomic adds with no allocation and no configuration, and any percentile is reported
// within 1/16 (6.25 %) of the true value. Minimum, maximum and count are exact.
// Recording is thread-safe; a summary taken while others record is a consistent-enough
// snapshot for telemetry.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "lfr/platform/clock.hpp"

namespace lfr {

struct LatencySummary {
  std::uint64_t count = 0;
  Duration min{};
  Duration max{};
  Duration mean{};
  Duration p50{};
  Duration p90{};
  Duration p99{};
  Duration p999{};
};

class LatencyHistogram {
 public:
  static constexpr unsigned kSubBucketBits = 4;
  static constexpr std::size_t kSubBuckets = std::size_t{1} << kSubBucketBits;
  // Values below kSubBuckets get one exact bucket each; every octave above gets kSubBuckets.
  static constexpr std::size_t kBucketCount = kSubBuckets + (64 - kSubBucketBits) * kSubBuckets;

  LatencyHistogram() = default;
  LatencyHistogram(const LatencyHistogram&) = delete;
  LatencyHistogram& operator=(const LatencyHistogram&) = delete;

  // Negative durations (a clock misuse) are recorded as zero.
  void record(Duration d) noexcept;
  [[nodiscard]] std::uint64_t count() const noexcept {
    return count_.load(std::memory_order_relaxed);
  }
  // q in [0, 1]; reports the upper edge of the bucket holding the q-quantile, capped at
  // the exact maximum (so p100 == max). Zero when empty.
  [[nodiscard]] Duration percentile(double q) const noexcept;
  [[nodiscard]] LatencySummary summary() const noexcept;
  void reset() noexcept;

  // Bucket arithmetic, public for tests.
  [[nodiscard]] static std::size_t bucket_of(std::uint64_t ns) noexcept;
  [[nodiscard]] static std::uint64_t bucket_upper(std::size_t bucket) noexcept;

 private:
  std::array<std::atomic<std::uint64_t>, kBucketCount> buckets_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> sum_{0};
  std::atomic<std::uint64_t> min_{UINT64_MAX};
  std::atomic<std::uint64_t> max_{0};
};

}  // namespace lfr
