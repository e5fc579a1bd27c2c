#include "lfr/platform/latency_histogram.hpp"

#include <bit>
#include <cmath>

namespace lfr {

std::size_t LatencyHistogram::bucket_of(std::uint64_t ns) noexcept {
  if (ns < kSubBuckets) {
    return static_cast<std::size_t>(ns);
  }
  const auto octave = static_cast<unsigned>(std::bit_width(ns) - 1);  // >= kSubBucketBits
  const unsigned shift = octave - kSubBucketBits;
  const auto sub = static_cast<std::size_t>((ns >> shift) - kSubBuckets);
  return kSubBuckets + shift * kSubBuckets + sub;
}

std::uint64_t LatencyHistogram::bucket_upper(std::size_t bucket) noexcept {
  if (bucket < kSubBuckets) {
    return bucket;
  }
  const std::size_t shift = (bucket - kSubBuckets) / kSubBuckets;
  const std::size_t sub = (bucket - kSubBuckets) % kSubBuckets;
  const std::uint64_t lower = static_cast<std::uint64_t>(kSubBuckets + sub) << shift;
  return lower + ((std::uint64_t{1} << shift) - 1);
}

void LatencyHistogram::record(Duration d) noexcept {
  const std::uint64_t ns = d.count() > 0 ? static_cast<std::uint64_t>(d.count()) : 0;
  buckets_[bucket_of(ns)].fetch_add(1, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  sum_.fetch_add(ns, std::memory_order_relaxed);
  std::uint64_t seen = min_.load(std::memory_order_relaxed);
  while (ns < seen && !min_.compare_exchange_weak(seen, ns, std::memory_order_relaxed)) {
  }
  seen = max_.load(std::memory_order_relaxed);
  while (ns > seen && !max_.compare_exchange_weak(seen, ns, std::memory_order_relaxed)) {
  }
}

Duration LatencyHistogram::percentile(double q) const noexcept {
  const std::uint64_t total = count();
  if (total == 0) {
    return Duration::zero();
  }
  q = q < 0.0 ? 0.0 : (q > 1.0 ? 1.0 : q);
  // The rank of the q-quantile among `total` sorted samples, 1-based.
  auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total)));
  rank = rank == 0 ? 1 : rank;
  const std::uint64_t max = max_.load(std::memory_order_relaxed);
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBucketCount; ++b) {
    seen += buckets_[b].load(std::memory_order_relaxed);
    if (seen >= rank) {
      const std::uint64_t upper = bucket_upper(b);
      return Duration(static_cast<Duration::rep>(upper < max ? upper : max));
    }
  }
  return Duration(static_cast<Duration::rep>(max));
}

LatencySummary LatencyHistogram::summary() const noexcept {
  LatencySummary s;
  s.count = count();
  if (s.count == 0) {
    return s;
  }
  s.min = Duration(static_cast<Duration::rep>(min_.load(std::memory_order_relaxed)));
  s.max = Duration(static_cast<Duration::rep>(max_.load(std::memory_order_relaxed)));
  s.mean = Duration(static_cast<Duration::rep>(sum_.load(std::memory_order_relaxed) / s.count));
  s.p50 = percentile(0.50);
  s.p90 = percentile(0.90);
  s.p99 = percentile(0.99);
  s.p999 = percentile(0.999);
  return s;
}

void LatencyHistogram::reset() noexcept {
  for (auto& b : buckets_) {
    b.store(0, std::memory_order_relaxed);
  }
  count_.store(0, std::memory_order_relaxed);
  sum_.store(0, std::memory_order_relaxed);
  min_.store(UINT64_MAX, std::memory_order_relaxed);
  max_.store(0, std::memory_order_relaxed);
}

}  // namespace lfr
