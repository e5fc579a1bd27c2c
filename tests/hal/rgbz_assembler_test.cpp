// RGBz frames from two streaming cameras: paired by trigger or time, depth registered, every
// frame accounted for from each camera through the pairing to the consumer, nothing
// allocated while streaming.
#include "lfr/hal/sync/rgbz_assembler.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

#include "lfr/platform/simulated_clock.hpp"
#include "lfr/testing/allocation_guard.hpp"
#include "scripted_camera.hpp"

namespace {

using namespace std::chrono_literals;
using lfr::hal::CameraConfig;
using lfr::hal::DropReason;
using lfr::hal::Error;
using lfr::hal::PixelFormat;
using lfr::hal::RgbzAssembler;
using lfr::hal::RgbzConfig;
using lfr::hal::RgbzFrame;
using lfr::hal::StreamStats;
using lfr::testing::ScriptedCamera;
using lfr::testing::ScriptedCameraOptions;

constexpr std::uint32_t kWidth = 32;
constexpr std::uint32_t kHeight = 24;

// Frame n's depth: a plane whose distance tells which frame it came from.
float plane_of(std::uint32_t n) {
  return 1.0f + 0.01f * float(n % 64);
}

void fill_colour(std::uint32_t n, std::span<std::byte> data) {
  std::memset(data.data(), 0, data.size());
  std::memcpy(data.data(), &n, sizeof n);
}

void fill_depth(std::uint32_t n, std::span<std::byte> data) {
  const float z = plane_of(n);
  for (std::size_t i = 0; i + sizeof z <= data.size(); i += sizeof z) {
    std::memcpy(data.data() + i, &z, sizeof z);
  }
}

std::uint32_t colour_number(const RgbzFrame& f) {
  std::uint32_t n = 0;
  std::memcpy(&n, f.colour.data.data(), sizeof n);
  return n;
}

ScriptedCameraOptions colour_options() {
  ScriptedCameraOptions o;
  o.sensor_id = 1;
  o.fill = fill_colour;
  return o;
}

ScriptedCameraOptions depth_options() {
  ScriptedCameraOptions o;
  o.sensor_id = 2;
  o.fill = fill_depth;
  return o;
}

RgbzConfig rig() {
  RgbzConfig c;
  c.colour.width = c.depth.width = kWidth;
  c.colour.height = c.depth.height = kHeight;
  // The same optics and no baseline: the registered depth is the depth image itself.
  c.colour.intrinsics = c.depth.intrinsics = {30.0f, 30.0f, 15.5f, 11.5f};
  c.sync.capacity = 32;
  c.sync.max_wait = 500ms;
  return c;
}

CameraConfig colour_config() {
  CameraConfig c;
  c.width = kWidth;
  c.height = kHeight;
  c.format = PixelFormat::rgb8;
  c.buffers = 40;
  return c;
}

CameraConfig depth_config() {
  CameraConfig c = colour_config();
  c.format = PixelFormat::depth_m32f;
  return c;
}

struct Rig {
  ScriptedCamera colour;
  ScriptedCamera depth;
  std::unique_ptr<RgbzAssembler> assembler;

  Rig(const ScriptedCameraOptions& c, const ScriptedCameraOptions& d, const RgbzConfig& config)
      : colour(c), depth(d) {
    EXPECT_TRUE(colour.acquire());
    EXPECT_TRUE(depth.acquire());
    assembler = RgbzAssembler::create(colour, depth, config).value();
    EXPECT_TRUE(assembler->configure(colour_config(), depth_config()));
  }
  [[nodiscard]] bool finished() const { return colour.finished() && depth.finished(); }
};

// `frames` pairs into an assembler with two RGBz frames and `ready` waiting places.
Rig small_rig(std::uint32_t frames, std::size_t ready) {
  ScriptedCameraOptions c = colour_options();
  ScriptedCameraOptions d = depth_options();
  c.frames = d.frames = frames;
  RgbzConfig config = rig();
  config.frames = 2;
  config.ready = ready;
  return Rig(c, d, config);
}

// What a consumer saw, kept in preallocated storage so that checking allocates nothing.
struct Seen {
  std::vector<std::uint32_t> colour;
  std::vector<std::uint32_t> depth;
  std::vector<std::uint32_t> trigger_colour;
  std::vector<std::uint32_t> trigger_depth;
  std::size_t wrong_depth = 0;
  explicit Seen(std::size_t n) {
    colour.reserve(n);
    depth.reserve(n);
    trigger_colour.reserve(n);
    trigger_depth.reserve(n);
  }
  void add(const RgbzFrame& f) {
    colour.push_back(colour_number(f));
    depth.push_back(f.depth.sequence);
    trigger_colour.push_back(f.colour.info.trigger_id);
    trigger_depth.push_back(f.depth.trigger_id);
    const float z = plane_of(f.depth.sequence);
    for (const float d : f.depth_m) {
      wrong_depth += d != z ? 1u : 0u;
    }
  }
};

// Pops until both cameras are done and nothing more comes; `hold` per frame.
void consume(Rig& r, Seen& seen, std::chrono::microseconds hold = 0us) {
  int quiet = 0;
  while (quiet < 3) {
    auto f = r.assembler->pop(50ms);
    if (!f) {
      quiet += r.finished() ? 1 : 0;
      continue;
    }
    seen.add(*f);
    if (hold.count() > 0) {
      std::this_thread::sleep_for(hold);
    }
    EXPECT_TRUE(r.assembler->release(*f));
  }
}

// Every frame accounted for, from the cameras through the pairing to the consumer.
void expect_accounted(Rig& r) {
  const auto& sync = *r.assembler->stats().sync;
  const StreamStats& rgbz = r.assembler->stats().frames;
  EXPECT_TRUE(r.colour.stats().frames.conserved());
  EXPECT_TRUE(r.depth.stats().frames.conserved());
  EXPECT_EQ(r.colour.stats().frames.completed.value(), sync.colour.received.value());
  EXPECT_EQ(r.depth.stats().frames.completed.value(), sync.depth.received.value());
  EXPECT_TRUE(sync.colour.conserved());
  EXPECT_TRUE(sync.depth.conserved());
  EXPECT_EQ(sync.colour.completed.value(), rgbz.received.value());
  EXPECT_EQ(sync.depth.completed.value(), rgbz.received.value());
  EXPECT_TRUE(rgbz.conserved());
}

TEST(RgbzAssembler, PairsByTriggerRegistersDepthAndAccountsForEveryFrame) {
  ScriptedCameraOptions d = depth_options();
  d.frames = 140;
  d.lose_every = 7;  // 20 depth frames never arrive: their colour frames cannot pair
  d.period = 4ms;
  ScriptedCameraOptions c = colour_options();
  c.frames = 140;
  c.period = 4ms;
  Rig r(c, d, rig());
  Seen seen(200);
  ASSERT_TRUE(r.assembler->start());
  // The first pair belongs to start-up: the cameras' threads begin running only now, and
  // their first steps may allocate inside the C library or a sanitizer's runtime.
  const RgbzFrame first = r.assembler->pop(2s).value();
  seen.add(first);
  ASSERT_TRUE(r.assembler->release(first));
  lfr::testing::AllocationGuard guard;
  consume(r, seen);
  const auto allocations = guard.allocations();
  ASSERT_TRUE(r.assembler->stop());

  EXPECT_EQ(allocations, 0u) << "allocations while streaming";
  const auto& sync = *r.assembler->stats().sync;
  EXPECT_EQ(sync.pairs_by_trigger.value(), 120u);
  EXPECT_EQ(sync.colour.dropped_for(DropReason::unpaired), 20u);
  EXPECT_EQ(sync.depth.dropped_for(DropReason::unpaired), 0u);
  const StreamStats& rgbz = r.assembler->stats().frames;
  EXPECT_EQ(rgbz.completed.value(), seen.colour.size());
  EXPECT_GE(seen.colour.size(), 60u) << "the consumer kept up with few pairs";
  for (std::size_t i = 0; i < seen.colour.size(); ++i) {
    EXPECT_EQ(seen.colour[i], seen.depth[i]) << "pair " << i;
    EXPECT_EQ(seen.trigger_colour[i], seen.trigger_depth[i]) << "pair " << i;
    EXPECT_NE(seen.colour[i] % 7, 6u) << "a colour frame paired with a depth frame never sent";
  }
  EXPECT_EQ(seen.wrong_depth, 0u) << "registered depth other than the pair's depth frame";
  expect_accounted(r);
}

// Fault test: a depth camera that now and then refuses a frame back (and so loses a buffer):
// each refusal is counted, not dropped silently, and the pairing goes on with what is left.
TEST(RgbzAssembler, AFrameTheCameraRefusesBackIsCounted) {
  ScriptedCameraOptions c = colour_options();
  ScriptedCameraOptions d = depth_options();
  c.frames = d.frames = 60;
  d.refuse_release_every = 10;
  Rig r(c, d, rig());
  Seen seen(100);
  ASSERT_TRUE(r.assembler->start());
  consume(r, seen);
  ASSERT_TRUE(r.assembler->stop());
  const auto refused = r.assembler->stats().refused_releases.value();
  std::printf("depth frames refused back: %llu\n", static_cast<unsigned long long>(refused));
  EXPECT_GE(refused, 5u);
  EXPECT_GE(seen.colour.size(), 30u);
  expect_accounted(r);
}

TEST(RgbzAssembler, PairsByDeviceTimeWithoutTriggers) {
  ScriptedCameraOptions c = colour_options();
  ScriptedCameraOptions d = depth_options();
  c.triggered = d.triggered = false;
  c.frames = d.frames = 60;
  d.device_time_offset_ns = 300'000;  // the depth exposure 0.3 ms after the colour one
  RgbzConfig config = rig();
  config.sync.time = lfr::hal::SyncTime::device;
  config.sync.window = 1ms;
  Rig r(c, d, config);
  Seen seen(100);
  ASSERT_TRUE(r.assembler->start());
  consume(r, seen);
  ASSERT_TRUE(r.assembler->stop());
  EXPECT_EQ(r.assembler->stats().sync->pairs_by_time.value(), 60u);
  for (std::size_t i = 0; i < seen.colour.size(); ++i) {
    EXPECT_EQ(seen.colour[i], seen.depth[i]) << "pair " << i;
  }
  EXPECT_EQ(seen.wrong_depth, 0u);
  expect_accounted(r);
}

TEST(RgbzAssembler, ASlowConsumerGetsTheFreshestPairsAndTheRestAreCounted) {
  Rig r = small_rig(100, 1);
  Seen seen(200);
  ASSERT_TRUE(r.assembler->start());
  consume(r, seen, 8ms);  // four camera frames per popped one
  ASSERT_TRUE(r.assembler->stop());
  const StreamStats& rgbz = r.assembler->stats().frames;
  EXPECT_GT(rgbz.dropped_for(DropReason::pool_exhausted), 30u);
  EXPECT_GT(rgbz.completed.value(), 5u);
  for (std::size_t i = 1; i < seen.colour.size(); ++i) {
    EXPECT_GT(seen.colour[i], seen.colour[i - 1]) << "pairs out of order";
  }
  expect_accounted(r);
}

TEST(RgbzAssembler, HoldingEveryFrameIsAClearErrorAndStopDropsWhatWaits) {
  Rig r = small_rig(30, 2);
  ASSERT_TRUE(r.assembler->start());
  const RgbzFrame a = r.assembler->pop(2s).value();
  const RgbzFrame b = r.assembler->pop(2s).value();
  EXPECT_EQ(r.assembler->pop(10ms).error(), Error::pool_exhausted);
  while (!r.finished()) {
    std::this_thread::sleep_for(5ms);
  }
  std::this_thread::sleep_for(20ms);
  ASSERT_TRUE(r.assembler->stop());
  // Held frames can be handed back after stop, once each.
  EXPECT_TRUE(r.assembler->release(a));
  EXPECT_TRUE(r.assembler->release(b));
  EXPECT_EQ(r.assembler->release(b).error(), Error::wrong_state);
  const StreamStats& rgbz = r.assembler->stats().frames;
  EXPECT_EQ(rgbz.completed.value(), 2u);
  EXPECT_EQ(rgbz.dropped_for(DropReason::stopped), 2u);
  EXPECT_EQ(rgbz.dropped_for(DropReason::pool_exhausted), 26u);
  expect_accounted(r);
}

TEST(RgbzAssembler, RefusesWhatDoesNotFitTheRig) {
  ScriptedCamera colour(colour_options());
  ScriptedCamera depth(depth_options());
  ASSERT_TRUE(colour.acquire());
  ASSERT_TRUE(depth.acquire());
  RgbzConfig none = rig();
  none.frames = 0;
  EXPECT_EQ(RgbzAssembler::create(colour, depth, none).error(), Error::invalid_configuration);
  RgbzConfig blind = rig();
  blind.depth.intrinsics.fx = 0.0f;
  EXPECT_EQ(RgbzAssembler::create(colour, depth, blind).error(), Error::invalid_configuration);
  auto a = RgbzAssembler::create(colour, depth, rig()).value();
  CameraConfig small = colour_config();
  small.width = kWidth / 2;
  EXPECT_EQ(a->configure(small, depth_config()).error(), Error::invalid_configuration);
  CameraConfig mono = depth_config();
  mono.format = PixelFormat::mono16;
  EXPECT_EQ(a->configure(colour_config(), mono).error(), Error::unsupported_format);
  EXPECT_EQ(a->start().error(), Error::wrong_state);  // cameras not configured
  ASSERT_TRUE(a->configure(colour_config(), depth_config()));
  EXPECT_EQ(a->pop(1ms).error(), Error::timeout);  // configured, not started
}

// pop()'s timeout runs on the pairing's clock: an hour of simulated time passes in moments,
// and nothing but that clock ends the wait (the steady clock would keep it for the hour).
TEST(RgbzAssembler, APopTimesOutOnThePairingsClock) {
  lfr::SimulatedClock clock;
  ScriptedCamera colour(colour_options());
  ScriptedCamera depth(depth_options());
  ASSERT_TRUE(colour.acquire());
  ASSERT_TRUE(depth.acquire());
  RgbzConfig config = rig();
  config.sync.clock = &clock;
  auto a = RgbzAssembler::create(colour, depth, config).value();
  ASSERT_TRUE(a->configure(colour_config(), depth_config()));
  std::atomic<bool> done{false};
  std::thread waiter([&] {
    EXPECT_EQ(a->pop(std::chrono::hours(1)).error(), Error::timeout);
    done = true;
  });
  while (!done) {
    EXPECT_TRUE(clock.advance(std::chrono::minutes(1)));
    std::this_thread::sleep_for(1ms);
  }
  waiter.join();
  EXPECT_GE(clock.now() - lfr::Timestamp{}, std::chrono::hours(1));
}

}  // namespace
