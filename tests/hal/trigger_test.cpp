// The trigger: pulses matched to strobes, a missed trigger detected, a burst refused, and the
// libgpiod backend's clear errors where there are no GPIO lines.
#include "lfr/hal/gpio/trigger.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "lfr/hal/gpio/gpiod_trigger.hpp"
#include "lfr/hal/sim/simulated_trigger.hpp"
#include "lfr/platform/build_config.hpp"
#include "lfr/platform/simulated_clock.hpp"

namespace {

using namespace std::chrono_literals;
using lfr::hal::Error;
using lfr::hal::SimulatedCamera;
using lfr::hal::SimulatedTrigger;
using lfr::hal::TriggerConfig;

// Two cameras: colour on line 4 (strobe 200 us after the pulse, busy 30 ms), ToF on line 5
// (strobe 1 ms after, busy 25 ms); triggers at most every 33 ms.
struct Rig {
  lfr::SimulatedClock clock;
  std::unique_ptr<SimulatedTrigger> trigger;
  explicit Rig(lfr::Duration min_interval = 33ms) {
    TriggerConfig c;
    c.output_line = 17;
    c.min_interval = min_interval;
    c.clock = &clock;
    trigger = SimulatedTrigger::create(c, {{4, 200us, 30ms}, {5, 1ms, 25ms}}).value();
  }
  // Fires, then collects the strobes due: the trigger id each one answered.
  std::vector<std::uint32_t> fire_and_collect() {
    std::vector<std::uint32_t> answered;
    if (!trigger->fire()) {
      return answered;
    }
    while (auto s = trigger->wait_strobe(5ms)) {
      answered.push_back(s->trigger_id);
    }
    return answered;
  }
};

TEST(Trigger, EveryPulseIsAnsweredByEveryCameraWithItsId) {
  Rig r;
  for (std::uint32_t id = 1; id <= 30; ++id) {
    const auto answered = r.fire_and_collect();
    ASSERT_EQ(answered.size(), 2u) << "trigger " << id;
    EXPECT_EQ(answered[0], id);
    EXPECT_EQ(answered[1], id);
    ASSERT_TRUE(r.clock.advance(33ms));
  }
  const auto& s = r.trigger->stats();
  EXPECT_EQ(s.fired.value(), 30u);
  EXPECT_EQ(s.strobes.value(), 60u);
  EXPECT_EQ(s.missed.value(), 0u);
  EXPECT_EQ(s.unexpected.value(), 0u);
}

TEST(Trigger, StrobesCarryTheirLineCountAndTime) {
  Rig r;
  ASSERT_TRUE(r.trigger->fire());
  const auto first = r.trigger->wait_strobe(5ms).value();
  EXPECT_EQ(first.line, 4u);
  EXPECT_EQ(first.sequence, 1u);
  EXPECT_EQ(first.time - r.clock.now(), lfr::Duration(200us));
  const auto second = r.trigger->wait_strobe(5ms).value();
  EXPECT_EQ(second.line, 5u);
  EXPECT_EQ(second.time - r.clock.now(), lfr::Duration(1ms));
  EXPECT_EQ(r.trigger->wait_strobe(5ms).error(), Error::timeout);
}

// Fault test: one camera misses a trigger; the next strobe still answers the right trigger
// and the lost one is counted.
TEST(Trigger, AMissedTriggerIsDetectedAndTheNextOneStillMatches) {
  Rig r;
  ASSERT_EQ(r.fire_and_collect().size(), 2u);
  ASSERT_TRUE(r.clock.advance(33ms));
  r.trigger->miss_next(5, 1);
  const auto lost = r.fire_and_collect();  // trigger 2: only the colour camera answers
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0], 2u);
  ASSERT_TRUE(r.clock.advance(33ms));
  const auto next = r.fire_and_collect();  // trigger 3: both, matched to 3, not to 2
  ASSERT_EQ(next.size(), 2u);
  EXPECT_EQ(next[0], 3u);
  EXPECT_EQ(next[1], 3u);
  EXPECT_EQ(r.trigger->stats().missed.value(), 1u);
  EXPECT_EQ(r.trigger->stats().unexpected.value(), 0u);
}

// Fault test: a burst of triggers faster than the frame rate. Sooner than min_interval, fire()
// refuses; with no interval set, a busy camera ignores the pulse and it counts as missed.
TEST(Trigger, ABurstFasterThanTheFrameRateIsRefusedOrCountedAsMissed) {
  Rig r;
  ASSERT_TRUE(r.trigger->fire());
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(r.clock.advance(5ms));
    EXPECT_EQ(r.trigger->fire().error(), Error::trigger_too_soon);
  }
  EXPECT_EQ(r.trigger->stats().refused.value(), 5u);
  EXPECT_EQ(r.trigger->stats().fired.value(), 1u);

  Rig unguarded(0ms);
  std::size_t strobes = 0;
  for (int i = 0; i < 10; ++i) {  // 10 pulses 10 ms apart: the cameras take every third
    strobes += unguarded.fire_and_collect().size();
    ASSERT_TRUE(unguarded.clock.advance(10ms));
  }
  // Nothing more comes; the call lets the book expire what went unanswered.
  EXPECT_EQ(unguarded.trigger->wait_strobe(0ms).error(), Error::timeout);
  const auto& s = unguarded.trigger->stats();
  EXPECT_EQ(s.fired.value(), 10u);
  EXPECT_EQ(s.strobes.value(), strobes);
  EXPECT_EQ(s.missed.value() + s.strobes.value(), 20u) << "each camera answers or misses each";
  EXPECT_GE(s.missed.value(), 10u);
  EXPECT_EQ(s.unexpected.value(), 0u);
}

TEST(Trigger, DuplicateStrobeLinesAreRefused) {
  lfr::SimulatedClock clock;
  TriggerConfig c;
  c.clock = &clock;
  EXPECT_FALSE(SimulatedTrigger::create(c, {{4, 1ms, 30ms}, {4, 1ms, 30ms}}));
}

TEST(GpiodTrigger, AMissingChipIsAClearError) {
  TriggerConfig c;
  c.strobe_lines = {1};
  const auto t = lfr::hal::GpiodTrigger::create("lfr-no-such-gpiochip", c);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error(), LFR_WITH_GPIOD ? Error::device_not_found : Error::backend_unavailable);
}

}  // namespace
