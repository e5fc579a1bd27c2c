#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <random>
#include <thread>
#include <vector>

#include "lfr/platform/counter.hpp"
#include "lfr/platform/latency_histogram.hpp"

namespace {

using lfr::Duration;
using lfr::LatencyHistogram;

TEST(Counter, CountsFromSeveralThreads) {
  lfr::Counter c;
  std::thread t([&] {
    for (int i = 0; i < 10000; ++i) {
      c.add();
    }
  });
  for (int i = 0; i < 10000; ++i) {
    c.add(2);
  }
  t.join();
  EXPECT_EQ(c.value(), 30000u);
  c.reset();
  EXPECT_EQ(c.value(), 0u);
}

TEST(LatencyHistogram, BucketsTileTheWholeRangeWithoutGaps) {
  std::uint64_t expected_lower = 0;
  for (std::size_t b = 0; b < LatencyHistogram::kBucketCount; ++b) {
    EXPECT_EQ(LatencyHistogram::bucket_of(expected_lower), b);
    const std::uint64_t upper = LatencyHistogram::bucket_upper(b);
    EXPECT_EQ(LatencyHistogram::bucket_of(upper), b);
    if (b + 1 == LatencyHistogram::kBucketCount) {
      EXPECT_EQ(upper, UINT64_MAX);
    } else {
      expected_lower = upper + 1;
    }
  }
}

TEST(LatencyHistogram, BucketWidthIsWithinOneSixteenthOfItsValue) {
  for (std::size_t b = LatencyHistogram::kSubBuckets; b < LatencyHistogram::kBucketCount; ++b) {
    const std::uint64_t upper = LatencyHistogram::bucket_upper(b);
    const std::uint64_t lower = b == 0 ? 0 : LatencyHistogram::bucket_upper(b - 1) + 1;
    EXPECT_LE(static_cast<double>(upper - lower), static_cast<double>(lower) / 16.0 + 1.0);
  }
}

TEST(LatencyHistogram, EmptyHistogramReportsZeros) {
  LatencyHistogram h;
  const auto s = h.summary();
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.p99, Duration::zero());
  EXPECT_EQ(h.percentile(0.5), Duration::zero());
}

TEST(LatencyHistogram, PercentilesMatchASortedReferenceWithinBucketResolution) {
  LatencyHistogram h;
  std::mt19937_64 rng(42);
  // Log-normal latencies around 2 ms with a tail, like a real frame pipeline.
  std::lognormal_distribution<double> dist(std::log(2e6), 0.6);
  std::vector<std::int64_t> samples;
  for (int i = 0; i < 50000; ++i) {
    const auto ns = static_cast<std::int64_t>(dist(rng));
    samples.push_back(ns);
    h.record(Duration(ns));
  }
  std::sort(samples.begin(), samples.end());
  for (double q : {0.01, 0.5, 0.9, 0.99, 0.999}) {
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(samples.size())));
    const double exact = static_cast<double>(samples[rank - 1]);
    const double got = static_cast<double>(h.percentile(q).count());
    EXPECT_GE(got, exact) << "q=" << q << ": reports the bucket's upper edge";
    EXPECT_LE(got, exact * (1.0 + 1.0 / 16.0) + 1.0) << "q=" << q;
  }
  const auto s = h.summary();
  EXPECT_EQ(s.count, samples.size());
  EXPECT_EQ(s.min.count(), samples.front());
  EXPECT_EQ(s.max.count(), samples.back());
  EXPECT_EQ(h.percentile(1.0).count(), samples.back());
}

TEST(LatencyHistogram, SmallValuesAreExactAndNegativeBecomesZero) {
  LatencyHistogram h;
  h.record(Duration(3));
  h.record(Duration(-5));
  EXPECT_EQ(h.percentile(0.0).count(), 0);
  EXPECT_EQ(h.percentile(1.0).count(), 3);
  EXPECT_EQ(h.summary().min.count(), 0);
}

TEST(LatencyHistogram, ConcurrentRecordingLosesNothing) {
  LatencyHistogram h;
  auto work = [&h] {
    for (int i = 1; i <= 20000; ++i) {
      h.record(Duration(i));
    }
  };
  std::thread a(work);
  std::thread b(work);
  a.join();
  b.join();
  EXPECT_EQ(h.count(), 40000u);
  EXPECT_EQ(h.summary().max.count(), 20000);
  EXPECT_EQ(h.summary().mean.count(), 10000);  // (1 + 20000) / 2, integer division
  h.reset();
  EXPECT_EQ(h.count(), 0u);
}

}  // namespace
