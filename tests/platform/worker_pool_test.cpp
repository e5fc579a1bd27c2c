#include "lfr/platform/worker_pool.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace {

TEST(WorkerPool, RefusesNoLanesAndTooMany) {
  EXPECT_EQ(lfr::WorkerPool::create(0).error(), lfr::Error::invalid_argument);
  EXPECT_EQ(lfr::WorkerPool::create(lfr::WorkerPool::kMaxLanes + 1).error(),
            lfr::Error::invalid_argument);
}

TEST(WorkerPool, ReportsItsLanes) {
  EXPECT_EQ(lfr::WorkerPool::create(1).value()->lanes(), 1u);
  EXPECT_EQ(lfr::WorkerPool::create(3).value()->lanes(), 3u);
}

TEST(WorkerPool, RunsEveryIndexExactlyOnce) {
  auto pool = lfr::WorkerPool::create(4).value();
  for (const std::size_t count : {0u, 1u, 2u, 3u, 7u, 1000u}) {
    std::vector<std::atomic<int>> runs(count);
    auto body = [&](std::size_t i, std::size_t) { runs[i].fetch_add(1); };
    pool->run(count, body);
    for (std::size_t i = 0; i < count; ++i) {
      EXPECT_EQ(runs[i].load(), 1) << "index " << i << " of " << count;
    }
  }
}

TEST(WorkerPool, SingleLaneRunsEverythingOnTheCaller) {
  auto pool = lfr::WorkerPool::create(1).value();
  const std::thread::id caller = std::this_thread::get_id();
  bool elsewhere = false;
  std::size_t lanes_seen = 0;
  auto body = [&](std::size_t, std::size_t lane) {
    elsewhere = elsewhere || std::this_thread::get_id() != caller;
    lanes_seen |= std::size_t{1} << lane;
  };
  pool->run(50, body);
  EXPECT_FALSE(elsewhere);
  EXPECT_EQ(lanes_seen, 1u);
}

TEST(WorkerPool, EachLaneIsOneThreadRunningOneTaskAtATime) {
  constexpr std::size_t kLanes = 3;
  auto pool = lfr::WorkerPool::create(kLanes).value();
  std::array<std::atomic<int>, kLanes> busy{};
  std::array<std::thread::id, kLanes> owner{};
  std::mutex owner_mutex;
  std::atomic<int> overlaps{0};
  std::atomic<int> bad_lanes{0};
  std::set<std::thread::id> threads;
  auto body = [&](std::size_t, std::size_t lane) {
    if (lane >= kLanes) {
      bad_lanes.fetch_add(1);
      return;
    }
    if (busy[lane].exchange(1) != 0) {
      overlaps.fetch_add(1);
    }
    {
      const std::lock_guard lock(owner_mutex);
      if (owner[lane] == std::thread::id{}) {
        owner[lane] = std::this_thread::get_id();
      } else if (owner[lane] != std::this_thread::get_id()) {
        bad_lanes.fetch_add(1);
      }
      threads.insert(std::this_thread::get_id());
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    busy[lane].store(0);
  };
  for (int batch = 0; batch < 5; ++batch) {
    pool->run(40, body);
  }
  EXPECT_EQ(overlaps.load(), 0);
  EXPECT_EQ(bad_lanes.load(), 0);
  EXPECT_EQ(owner[0], std::this_thread::get_id());  // lane 0 is the caller
  // Tasks that sleep leave the workers time to wake: more than the caller took part.
  EXPECT_GT(threads.size(), 1u);
}

TEST(WorkerPool, ManySmallBatchesInARowAllComplete) {
  auto pool = lfr::WorkerPool::create(2).value();
  std::atomic<std::size_t> sum{0};
  auto body = [&](std::size_t i, std::size_t) { sum.fetch_add(i + 1); };
  for (int batch = 0; batch < 5000; ++batch) {
    pool->run(4, body);  // 1 + 2 + 3 + 4
  }
  EXPECT_EQ(sum.load(), 5000u * 10u);
}

TEST(WorkerPool, WritesOfOneBatchAreVisibleToTheCallerAndTheNextBatch) {
  auto pool = lfr::WorkerPool::create(3).value();
  std::vector<int> values(256, 0);  // plain ints: the pool's own ordering must suffice
  for (int round = 1; round <= 20; ++round) {
    auto write = [&](std::size_t i, std::size_t) { values[i] = round * static_cast<int>(i); };
    pool->run(values.size(), write);
    for (std::size_t i = 0; i < values.size(); ++i) {
      ASSERT_EQ(values[i], round * static_cast<int>(i));
    }
    std::vector<int> expected(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      expected[i] = values[i] + values[(i + 1) % values.size()];
    }
    // A second batch reads what the first wrote (from a copy, as neighbours change).
    const std::vector<int> before = values;
    auto add_from_copy = [&](std::size_t i, std::size_t) {
      values[i] = before[i] + before[(i + 1) % before.size()];
    };
    pool->run(values.size(), add_from_copy);
    EXPECT_EQ(values, expected);
  }
}

TEST(WorkerPool, CallsFromSeveralThreadsTakeTurns) {
  // Two owners share one pool. Were their batches to mix, one would overwrite the other's
  // task and count mid-batch: indices would run twice or never, and the sums would be off.
  auto pool = lfr::WorkerPool::create(3).value();
  std::array<std::atomic<std::size_t>, 2> sums{};
  auto caller = [&](std::size_t who) {
    auto body = [&](std::size_t i, std::size_t) { sums[who].fetch_add(i + 1); };
    for (int batch = 0; batch < 500; ++batch) {
      pool->run(8, body);  // 1 + ... + 8 = 36
    }
  };
  std::thread other(caller, 1);
  caller(0);
  other.join();
  EXPECT_EQ(sums[0].load(), 500u * 36u);
  EXPECT_EQ(sums[1].load(), 500u * 36u);
}

}  // namespace
