// Trigger ids for frames that do not carry one: worked timelines, in nanoseconds, of strobes
// and frame arrivals (lost frames, exposure overlapping transfer, spurious strobes).
#include "lfr/hal/gpio/strobe_stamps.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace {

using namespace std::chrono_literals;
using lfr::hal::StrobeEvent;
using lfr::hal::StrobeStamps;

lfr::Timestamp at_ms(std::int64_t ms) {
  return lfr::Timestamp(std::chrono::milliseconds(ms));
}
StrobeEvent strobe(std::uint32_t id, std::int64_t ms) {
  return StrobeEvent{4, id, at_ms(ms), id};
}

TEST(StrobeStamps, AWindowThatIsNotPositiveIsRefused) {
  EXPECT_EQ(StrobeStamps::create(0ms).error(), lfr::hal::Error::invalid_configuration);
  EXPECT_EQ(StrobeStamps::create(-1ms).error(), lfr::hal::Error::invalid_configuration);
  EXPECT_EQ(StrobeStamps::create(20ms).value()->window(), 20ms);
}

TEST(StrobeStamps, EachFrameTakesTheStrobeBeforeIt) {
  auto s = StrobeStamps::create(20ms).value();
  for (std::uint32_t i = 1; i <= 3; ++i) {
    ASSERT_TRUE(s->record(strobe(i, 33 * i)));
    EXPECT_EQ(s->stamp(at_ms(33 * i + 12)), i);  // exposure + readout + transfer: 12 ms
  }
  EXPECT_EQ(s->stats().stamped.value(), 3u);
  EXPECT_EQ(s->stats().unstamped.value(), 0u);
}

TEST(StrobeStamps, TheNextExposuresStrobeWaitsForItsFrame) {
  // Frame 1 finishes arriving 5 ms after exposure 2 began: oldest first.
  auto s = StrobeStamps::create(40ms).value();
  ASSERT_TRUE(s->record(strobe(1, 0)));
  ASSERT_TRUE(s->record(strobe(2, 33)));
  EXPECT_EQ(s->stamp(at_ms(38)), 1u);
  EXPECT_EQ(s->stamp(at_ms(71)), 2u);
  EXPECT_EQ(s->stamp(at_ms(104)), 0u);  // no strobe for it
  EXPECT_EQ(s->stats().unstamped.value(), 1u);
}

TEST(StrobeStamps, AStrobeWhoseFrameNeverCameIsPassedOver) {
  auto s = StrobeStamps::create(20ms).value();
  ASSERT_TRUE(s->record(strobe(1, 0)));   // frame lost on the network
  ASSERT_TRUE(s->record(strobe(2, 33)));  // its frame arrives at 45
  EXPECT_EQ(s->stamp(at_ms(45)), 2u);
  EXPECT_EQ(s->stats().unclaimed.value(), 1u);
}

TEST(StrobeStamps, AFrameHeldBackByResendsStillTakesItsOwnStrobe) {
  // Frame 1 arrives 100 ms after its exposure, frames 2 and 3 right behind it.
  auto s = StrobeStamps::create(1s).value();
  for (std::uint32_t i = 1; i <= 4; ++i) {
    ASSERT_TRUE(s->record(strobe(i, 33 * i)));
  }
  EXPECT_EQ(s->stamp(at_ms(133)), 1u);
  EXPECT_EQ(s->stamp(at_ms(134)), 2u);
  EXPECT_EQ(s->stamp(at_ms(135)), 3u);
}

TEST(StrobeStamps, TheStrobesOfFramesLostBetweenBlockIdsArePassedOver) {
  auto s = StrobeStamps::create(1s).value();
  for (std::uint32_t i = 1; i <= 4; ++i) {
    ASSERT_TRUE(s->record(strobe(i, 33 * i)));
  }
  EXPECT_EQ(s->stamp(at_ms(40)), 1u);
  EXPECT_EQ(s->stamp(at_ms(140), 2), 4u);  // frames 2 and 3 never arrived
  EXPECT_EQ(s->stats().unclaimed.value(), 2u);
}

TEST(StrobeStamps, AFrameBeforeAnyStrobeKeepsZeroAndLeavesTheStrobeForTheNext) {
  auto s = StrobeStamps::create(20ms).value();
  ASSERT_TRUE(s->record(strobe(5, 100)));
  EXPECT_EQ(s->stamp(at_ms(90)), 0u);  // a free-running frame before the trigger
  EXPECT_EQ(s->stamp(at_ms(110)), 5u);
}

TEST(StrobeStamps, StrobesBeyondTheCapacityAreCountedNotKept) {
  auto s = StrobeStamps::create(1s).value();
  for (std::uint32_t i = 1; i <= StrobeStamps::kCapacity; ++i) {
    ASSERT_TRUE(s->record(strobe(i, i)));
  }
  EXPECT_FALSE(s->record(strobe(99, 99)));
  EXPECT_EQ(s->stats().overflow.value(), 1u);
  EXPECT_EQ(s->stamp(at_ms(1000)), 1u);
  EXPECT_TRUE(s->record(strobe(100, 100)));  // room again
}

}  // namespace
