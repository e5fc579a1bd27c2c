// Pairing colour and depth frames: by trigger, by time, and every frame that cannot pair
// dropped with a reason, also when timestamps jump.
#include "lfr/hal/sync/frame_sync.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "lfr/platform/simulated_clock.hpp"

namespace {

using namespace std::chrono_literals;
using lfr::hal::FrameSync;
using lfr::hal::FrameSyncConfig;
using lfr::hal::SyncFrame;
using lfr::hal::SyncStream;

constexpr auto kColour = SyncStream::colour;
constexpr auto kDepth = SyncStream::depth;

SyncFrame at(std::int64_t ms, std::uint32_t trigger = 0, std::size_t slot = 0) {
  SyncFrame f;
  f.info.host_time = lfr::from_ns(ms * 1'000'000);
  f.info.device_time_ns = static_cast<std::uint64_t>(ms) * 1'000'000;
  f.info.trigger_id = trigger;
  f.slot = slot;
  return f;
}

// received == paired + dropped on both streams once nothing waits.
void expect_conserved(FrameSync& sync) {
  sync.flush();
  EXPECT_TRUE(sync.stats().colour.conserved());
  EXPECT_TRUE(sync.stats().depth.conserved());
}

struct Rig {
  lfr::SimulatedClock clock;
  FrameSync sync;
  explicit Rig(FrameSyncConfig c = {}) : sync(make(c, clock)) {}
  static FrameSync make(FrameSyncConfig c, const lfr::Clock& clock) {
    c.clock = &clock;
    return FrameSync::create(c).value();
  }
};

TEST(FrameSync, BadConfigurationsAreRefused) {
  FrameSyncConfig c;
  c.capacity = 0;
  EXPECT_FALSE(FrameSync::create(c));
  c = {};
  c.max_wait = 0ms;
  EXPECT_FALSE(FrameSync::create(c));
}

TEST(FrameSync, FramesOfOneTriggerPairWhateverTheirTimes) {
  Rig r;
  EXPECT_FALSE(r.sync.push(kColour, at(0, 7, 1)).paired);
  const auto p = r.sync.push(kDepth, at(40, 7, 2));  // far outside the time window
  ASSERT_TRUE(p.paired);
  EXPECT_EQ(p.pair.colour.slot, 1u);
  EXPECT_EQ(p.pair.depth.slot, 2u);
  EXPECT_EQ(r.sync.stats().pairs_by_trigger.value(), 1u);
  expect_conserved(r.sync);
}

TEST(FrameSync, DifferentTriggersNeverPairEvenAtTheSameTime) {
  Rig r;
  EXPECT_FALSE(r.sync.push(kColour, at(0, 7)).paired);
  EXPECT_FALSE(r.sync.push(kDepth, at(0, 8)).paired);
  EXPECT_EQ(r.sync.waiting(kColour), 1u);
  EXPECT_EQ(r.sync.waiting(kDepth), 1u);
  expect_conserved(r.sync);
  EXPECT_EQ(r.sync.stats().colour.dropped_for(lfr::hal::DropReason::unpaired), 1u);
}

TEST(FrameSync, WithoutTriggersTheClosestFrameWithinTheWindowPairs) {
  Rig r;  // window 5 ms
  EXPECT_FALSE(r.sync.push(kDepth, at(100)).paired);
  EXPECT_FALSE(r.sync.push(kDepth, at(133)).paired);
  const auto p = r.sync.push(kColour, at(135, 0, 9));
  ASSERT_TRUE(p.paired);
  EXPECT_EQ(p.pair.depth.info.device_time_ns, 133'000'000u);
  // The depth frame at 100 ms was overtaken: its stream moved past it.
  ASSERT_EQ(p.drops().size(), 1u);
  EXPECT_EQ(p.drops()[0].info.device_time_ns, 100'000'000u);
  EXPECT_FALSE(r.sync.push(kColour, at(160)).paired) << "10 ms from nothing: waits";
  EXPECT_EQ(r.sync.stats().pairs_by_time.value(), 1u);
  expect_conserved(r.sync);
}

TEST(FrameSync, AFullQueueDropsItsOldestFrame) {
  FrameSyncConfig c;
  c.capacity = 2;
  Rig r(c);
  EXPECT_EQ(r.sync.push(kColour, at(0, 0, 1)).drops().size(), 0u);
  EXPECT_EQ(r.sync.push(kColour, at(33, 0, 2)).drops().size(), 0u);
  const auto third = r.sync.push(kColour, at(66, 0, 3));
  ASSERT_EQ(third.drops().size(), 1u);
  EXPECT_EQ(third.drops()[0].slot, 1u);
  EXPECT_EQ(r.sync.waiting(kColour), 2u);
  expect_conserved(r.sync);
}

TEST(FrameSync, FramesThatWaitTooLongExpire) {
  Rig r;  // max_wait 100 ms
  EXPECT_FALSE(r.sync.push(kColour, at(0, 0, 4)).paired);
  ASSERT_TRUE(r.clock.advance(50ms));
  EXPECT_EQ(r.sync.expire().drops().size(), 0u);
  ASSERT_TRUE(r.clock.advance(60ms));
  const auto e = r.sync.expire();
  ASSERT_EQ(e.drops().size(), 1u);
  EXPECT_EQ(e.drops()[0].slot, 4u);
  EXPECT_EQ(r.sync.waiting(kColour), 0u);
  expect_conserved(r.sync);
}

// Fault test: device timestamps jump forward and back, on both streams at once (a clock
// reset seen by both) and on one stream alone.
TEST(FrameSync, TimestampsJumpingForwardAndBackwardCostOnlyFramesThatCannotMatch) {
  FrameSyncConfig c;
  c.time = lfr::hal::SyncTime::device;
  Rig r(c);
  std::uint64_t pairs = 0;
  auto frame_pair = [&](std::int64_t colour_ms, std::int64_t depth_ms) {
    r.sync.push(kColour, at(colour_ms));  // pairs with the depth frame that follows, or not
    if (r.sync.push(kDepth, at(depth_ms + 1)).paired) {
      ++pairs;
    }
    ASSERT_TRUE(r.clock.advance(33ms));
  };
  for (int i = 0; i < 10; ++i) {
    frame_pair(i * 33, i * 33);
  }
  EXPECT_EQ(pairs, 10u);
  for (int i = 0; i < 10; ++i) {  // both jump forward 1000 s
    frame_pair(1'000'000 + i * 33, 1'000'000 + i * 33);
  }
  EXPECT_EQ(pairs, 20u);
  for (int i = 0; i < 10; ++i) {  // both jump back to 5 s
    frame_pair(5'000 + i * 33, 5'000 + i * 33);
  }
  EXPECT_EQ(pairs, 30u);
  for (int i = 0; i < 10; ++i) {  // the depth camera alone jumps 2 s forward: nothing pairs
    frame_pair(6'000 + i * 33, 8'000 + i * 33);
  }
  EXPECT_EQ(pairs, 30u);
  r.sync.expire();
  for (int i = 0; i < 10; ++i) {  // and back in step: pairing resumes
    frame_pair(7'000 + i * 33, 7'000 + i * 33);
  }
  EXPECT_GE(pairs, 39u);
  expect_conserved(r.sync);
  EXPECT_EQ(r.sync.stats().colour.received.value(), 50u);
  EXPECT_EQ(r.sync.stats().depth.received.value(), 50u);
  EXPECT_GE(r.sync.stats().depth.dropped_for(lfr::hal::DropReason::unpaired), 10u);
}

}  // namespace
