#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "lfr/platform/deadline.hpp"
#include "lfr/platform/simulated_clock.hpp"
#include "lfr/platform/steady_clock.hpp"

namespace {

using namespace std::chrono_literals;
using lfr::Deadline;
using lfr::SimulatedClock;
using lfr::SteadyClock;
using lfr::Timestamp;

TEST(SteadyClock, NeverGoesBackwardsAndAdvancesWithRealTime) {
  SteadyClock clock;
  const Timestamp a = clock.now();
  std::this_thread::sleep_for(2ms);
  const Timestamp b = clock.now();
  EXPECT_GE(b - a, 2ms);
  EXPECT_LT(b - a, 2s);
}

TEST(SimulatedClock, StandsStillUntilAdvanced) {
  SimulatedClock clock(lfr::from_ns(1000));
  EXPECT_EQ(lfr::to_ns(clock.now()), 1000);
  std::this_thread::sleep_for(1ms);
  EXPECT_EQ(lfr::to_ns(clock.now()), 1000);
  ASSERT_TRUE(clock.advance(5us));
  EXPECT_EQ(lfr::to_ns(clock.now()), 6000);
}

TEST(SimulatedClock, RefusesToGoBackwards) {
  SimulatedClock clock(lfr::from_ns(100));
  EXPECT_FALSE(clock.advance(-1ns));
  EXPECT_FALSE(clock.set(lfr::from_ns(99)));
  ASSERT_TRUE(clock.set(lfr::from_ns(500)));
  EXPECT_EQ(lfr::to_ns(clock.now()), 500);
}

TEST(SimulatedClock, ConcurrentAdvancesAllCount) {
  SimulatedClock clock;
  std::thread a([&] {
    for (int i = 0; i < 10000; ++i) {
      EXPECT_TRUE(clock.advance(1ns));
    }
  });
  for (int i = 0; i < 10000; ++i) {
    EXPECT_TRUE(clock.advance(1ns));
  }
  a.join();
  EXPECT_EQ(lfr::to_ns(clock.now()), 20000);
}

TEST(Deadline, CountsDownOnTheGivenClock) {
  SimulatedClock clock;
  const Deadline d = Deadline::after(clock, 10ms);
  EXPECT_EQ(d.remaining(clock), 10ms);
  EXPECT_FALSE(d.expired(clock));
  EXPECT_TRUE(d.allows(clock, 10ms));
  EXPECT_FALSE(d.allows(clock, 11ms));
  ASSERT_TRUE(clock.advance(7ms));
  EXPECT_EQ(d.remaining(clock), 3ms);
  ASSERT_TRUE(clock.advance(3ms));
  EXPECT_TRUE(d.expired(clock));
  ASSERT_TRUE(clock.advance(1s));
  EXPECT_EQ(d.remaining(clock), 0ns) << "never negative";
}

}  // namespace
