// The real-time building blocks, in steady state, never touch the heap.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <thread>

#include "lfr/platform/arena.hpp"
#include "lfr/platform/counter.hpp"
#include "lfr/platform/deadline.hpp"
#include "lfr/platform/fixed_vector.hpp"
#include "lfr/platform/latency_histogram.hpp"
#include "lfr/platform/log.hpp"
#include "lfr/platform/object_pool.hpp"
#include "lfr/platform/ring_buffer.hpp"
#include "lfr/platform/simulated_clock.hpp"
#include "lfr/platform/spsc_queue.hpp"
#include "lfr/platform/steady_clock.hpp"
#include "lfr/platform/worker_pool.hpp"
#include "lfr/testing/allocation_guard.hpp"

namespace {

using namespace std::chrono_literals;

struct Frame {
  std::uint32_t sequence = 0;
  std::uint8_t pixels[256] = {};
};

TEST(RealTimeBlocks, ThousandFramesAllocateNothingAfterInit) {
  // init: everything sized here, allocations allowed.
  lfr::SteadyClock steady;
  lfr::SimulatedClock clock;
  auto log = lfr::Log::create(clock, 256).value();
  auto arena = lfr::Arena::create(64 * 1024).value();
  auto pool = std::make_unique<lfr::ObjectPool<Frame, 8>>();
  auto queue = std::make_unique<lfr::SpscQueue<Frame*, 8>>();
  lfr::FixedVector<float, 128> keypoints;
  lfr::RingBuffer<lfr::Duration, 32> recent;
  lfr::LatencyHistogram latency;
  lfr::Counter processed;
  const lfr::Arena::Mark frame_start = arena.mark();

  // start: from here on, nothing may allocate.
  lfr::testing::AllocationGuard guard;
  for (std::uint32_t i = 0; i < 1000; ++i) {
    const lfr::Timestamp t0 = steady.now();
    const auto deadline = lfr::Deadline::after(clock, 33ms);
    Frame* frame = pool->acquire().value();
    frame->sequence = i;
    ASSERT_TRUE(queue->try_push(frame));
    Frame* got = queue->try_pop().value();
    auto scratch = arena.make_array<float>(512).value();
    scratch[0] = static_cast<float>(got->sequence);
    keypoints.clear();
    for (int k = 0; k < 100; ++k) {
      ASSERT_TRUE(keypoints.push_back(scratch[0]));
    }
    ASSERT_TRUE(arena.rewind(frame_start));
    ASSERT_TRUE(pool->release(got));
    if (i % 100 == 0) {
      EXPECT_TRUE(log.write(lfr::LogLevel::info, "frame %u, %zu keypoints, %lld ns left",
                            got->sequence, keypoints.size(),
                            static_cast<long long>(deadline.remaining(clock).count())));
    }
    const lfr::Duration elapsed = steady.now() - t0;
    latency.record(elapsed);
    recent.push_overwrite(elapsed);
    processed.add();
    ASSERT_TRUE(clock.advance(33ms));
  }
  const auto summary = latency.summary();
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(processed.value(), 1000u);
  EXPECT_EQ(summary.count, 1000u);
  EXPECT_EQ(log.written(), 10u);
}

// A pool's threads have started when create() returns: their batches, from the first on,
// allocate nothing, even where the machine is loaded and the threads start late (a pool made
// and used at once, many times over, as SIFT's and the renderers' are).
TEST(RealTimeBlocks, WorkerPoolBatchesAllocateNothingFromTheFirst) {
  for (int round = 0; round < 20; ++round) {
    auto pool = lfr::WorkerPool::create(8, "lfr-test").value();
    std::array<std::uint64_t, 64> sums{};
    auto body = [&](std::size_t i, std::size_t /*lane*/) noexcept { sums[i] += i; };
    const lfr::testing::AllocationGuard guard;
    for (int batch = 0; batch < 10; ++batch) {
      pool->run(sums.size(), body);
    }
    EXPECT_EQ(guard.allocations(), 0u) << "round " << round;
    EXPECT_EQ(sums[63], 630u);
  }
}

}  // namespace
