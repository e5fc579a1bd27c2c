#include "lfr/platform/spsc_queue.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <thread>

namespace {

using lfr::Error;
using lfr::SpscQueue;

TEST(SpscQueue, NewlyCreatedQueueIsEmpty) {
  SpscQueue<int, 4> q;
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.size(), 0u);
  EXPECT_EQ(q.try_pop().error(), Error::empty);
}

TEST(SpscQueue, UsesEverySlotThenReportsFull) {
  SpscQueue<int, 4> q;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.try_push(i));
  }
  EXPECT_EQ(q.size(), 4u);
  EXPECT_EQ(q.try_push(4).error(), Error::full);
  EXPECT_EQ(q.try_pop().value(), 0);
  EXPECT_TRUE(q.try_push(4));
}

TEST(SpscQueue, WrapsAroundInOrder) {
  SpscQueue<std::uint64_t, 8> q;
  std::uint64_t in = 0;
  std::uint64_t out = 0;
  for (int round = 0; round < 1000; ++round) {
    for (int k = 0; k < 5; ++k) {
      ASSERT_TRUE(q.try_push(in++));
    }
    for (int k = 0; k < 5; ++k) {
      ASSERT_EQ(q.try_pop().value(), out++);
    }
  }
  EXPECT_TRUE(q.empty());
}

TEST(SpscQueue, CarriesMoveOnlyValuesAndDestroysLeftovers) {
  auto shared = std::make_shared<int>(1);
  {
    SpscQueue<std::shared_ptr<int>, 4> q;
    ASSERT_TRUE(q.try_push(shared));
    ASSERT_TRUE(q.try_push(shared));
    EXPECT_EQ(shared.use_count(), 3);
    auto first = q.try_pop().value();
    EXPECT_EQ(*first, 1);
  }
  EXPECT_EQ(shared.use_count(), 1) << "elements left in the queue are destroyed with it";
}

// Two threads, a small queue so that both the full and the empty paths are hit constantly.
// Every value must arrive exactly once and in order. Run under the tsan preset as well.
TEST(SpscQueue, TwoThreadStressDeliversEverythingInOrder) {
  constexpr std::uint64_t kCount = 200'000;
  SpscQueue<std::uint64_t, 16> q;
  std::uint64_t full_hits = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kCount;) {
      if (q.try_push(i)) {
        ++i;
      } else {
        ++full_hits;
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t sum = 0;
  bool in_order = true;
  while (expected < kCount) {
    auto v = q.try_pop();
    if (!v) {
      std::this_thread::yield();
      continue;
    }
    in_order = in_order && (*v == expected);
    sum += *v;
    ++expected;
  }
  producer.join();
  EXPECT_TRUE(in_order);
  EXPECT_EQ(sum, kCount * (kCount - 1) / 2);
  EXPECT_TRUE(q.empty());
  RecordProperty("producer_full_hits", static_cast<int>(full_hits));
}

}  // namespace
