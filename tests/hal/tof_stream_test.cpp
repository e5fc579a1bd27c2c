// The ToF stream's accounting under faults: every frame the device sent is delivered or
// dropped with its reason, and received == completed + sum(dropped) at the end of each test.
#include "lfr/hal/tof/tof_stream.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "lfr/hal/sim/tof_simulator.hpp"

namespace {
namespace tof_stream_test {

using lfr::hal::DepthFrame;
using lfr::hal::DropReason;
using lfr::hal::TofStream;

constexpr std::uint16_t kW = 32;
constexpr std::uint16_t kH = 24;

lfr::hal::TofStreamConfig config(std::size_t buffers = 4) {
  lfr::hal::TofStreamConfig c;
  c.decoder.width = kW;
  c.decoder.height = kH;
  c.decoder.intrinsics = {30.0f, 30.0f, 15.5f, 11.5f};
  c.buffers = buffers;
  return c;
}

// Frames of a plane at 1.2 m, numbered as asked.
struct Device {
  lfr::hal::TofSimulator sim = lfr::hal::TofSimulator::create({}, kW, kH).value();
  std::vector<float> distance = std::vector<float>(std::size_t{kW} * kH, 1.2f);
  std::vector<float> reflectance = std::vector<float>(std::size_t{kW} * kH, 0.6f);

  std::vector<std::uint8_t> frame(std::uint32_t sequence) {
    std::vector<std::uint8_t> bytes(sim.frame_bytes());
    lfr::hal::TofFrameHeader stamp;
    stamp.sequence = sequence;
    stamp.trigger_id = sequence + 100;
    stamp.device_time_ns = 33'000'000ULL * sequence;
    EXPECT_TRUE(sim.synthesise(distance, reflectance, stamp, bytes));
    return bytes;
  }
};

lfr::Timestamp at(std::int64_t ms) {
  return lfr::from_ns(ms * 1'000'000);
}

TEST(TofStream, DeliversACleanStreamWithItsStamps) {
  auto stream = TofStream::create(config()).value();
  Device dev;
  for (std::uint32_t s = 0; s < 20; ++s) {
    const auto frame = stream.on_transfer(dev.frame(s), at(s));
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->info.sequence, s);
    EXPECT_EQ(frame->info.trigger_id, s + 100);
    EXPECT_EQ(frame->info.host_time, at(s));
    EXPECT_EQ(frame->info.format, lfr::hal::PixelFormat::depth_m32f);
    EXPECT_GT(frame->pixels.valid, std::size_t{kW} * kH * 95 / 100);
    double sum = 0.0;
    for (const float d : frame->depth_m) {
      sum += d;
    }
    // z of a sphere of radius 1.2 m seen over +-28 degrees: a little less than 1.2 on average.
    EXPECT_NEAR(sum / double(frame->pixels.valid), 1.13, 0.05);
    ASSERT_TRUE(stream.release(*frame));
  }
  EXPECT_EQ(stream.stats().completed.value(), 20u);
  EXPECT_EQ(stream.stats().dropped_total(), 0u);
  EXPECT_TRUE(stream.stats().conserved());
}

TEST(TofStream, EveryFaultIsADropWithItsReason) {
  auto stream = TofStream::create(config()).value();
  Device dev;
  auto other = lfr::hal::TofSimulator::create({}, 16, 16).value();  // another geometry
  for (std::uint32_t s = 0; s < 30; ++s) {
    std::vector<std::uint8_t> bytes = dev.frame(s);
    if (s == 5) {
      bytes.resize(bytes.size() / 2);  // truncated
    } else if (s == 8) {
      bytes[100] ^= 0x04;  // a flipped bit in the payload
    } else if (s == 11) {
      bytes[0] = 'X';  // not this protocol
    } else if (s >= 14 && s <= 16) {
      continue;  // lost on the way: the sequence will show it
    } else if (s == 20) {
      stream.on_transfer_failed();  // the transport gave up on this transfer
      continue;
    } else if (s == 24) {
      bytes.assign(other.frame_bytes(), 0);
      lfr::hal::TofFrameHeader stamp;
      stamp.sequence = s;
      ASSERT_TRUE(other.synthesise(std::vector<float>(256, 1.0f), std::vector<float>(256, 0.5f),
                                   stamp, bytes));
    }
    const auto frame = stream.on_transfer(bytes, at(s));
    if (frame) {
      ASSERT_TRUE(stream.release(*frame));
    }
  }
  const auto& st = stream.stats();
  EXPECT_EQ(st.received.value(), 30u);
  EXPECT_EQ(st.completed.value(), 22u);
  EXPECT_EQ(st.dropped_for(DropReason::incomplete_transfer), 2u);  // truncated, failed
  EXPECT_EQ(st.dropped_for(DropReason::bad_checksum), 1u);
  EXPECT_EQ(st.dropped_for(DropReason::protocol_error), 1u);
  EXPECT_EQ(st.dropped_for(DropReason::sequence_gap), 3u);  // 14 .. 16, not 5, 8, 11 or 20
  EXPECT_EQ(st.dropped_for(DropReason::wrong_geometry), 1u);
  EXPECT_TRUE(st.conserved());
}

TEST(TofStream, AConsumerHoldingEveryBufferCausesDropsUntilItReleases) {
  auto stream = TofStream::create(config(3)).value();
  Device dev;
  std::vector<DepthFrame> held;
  for (std::uint32_t s = 0; s < 3; ++s) {
    held.push_back(stream.on_transfer(dev.frame(s), at(s)).value());
  }
  EXPECT_EQ(stream.buffers_free(), 0u);
  const auto refused = stream.on_transfer(dev.frame(3), at(3));
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error(), DropReason::pool_exhausted);
  ASSERT_TRUE(stream.release(held[1]));
  EXPECT_FALSE(stream.release(held[1]));  // not out any more
  const auto next = stream.on_transfer(dev.frame(4), at(4));
  ASSERT_TRUE(next);
  EXPECT_EQ(next->slot, held[1].slot);  // the buffer came back round
  EXPECT_EQ(stream.stats().dropped_for(DropReason::pool_exhausted), 1u);
  EXPECT_EQ(stream.stats().dropped_for(DropReason::sequence_gap), 0u);
  EXPECT_TRUE(stream.stats().conserved());
}

TEST(TofStream, ADeviceThatCountsAgainIsNoGap) {
  auto stream = TofStream::create(config()).value();
  Device dev;
  for (const std::uint32_t s : {100u, 101u, 102u, 0u, 1u, 1u, 2u}) {  // reset without notice
    const auto frame = stream.on_transfer(dev.frame(s), at(s));
    ASSERT_TRUE(frame);
    ASSERT_TRUE(stream.release(*frame));
  }
  stream.restart();  // after a reconnect
  for (const std::uint32_t s : {50u, 52u}) {
    const auto frame = stream.on_transfer(dev.frame(s), at(s));
    ASSERT_TRUE(frame);
    ASSERT_TRUE(stream.release(*frame));
  }
  EXPECT_EQ(stream.stats().dropped_for(DropReason::sequence_gap), 1u);  // 51 only
  EXPECT_EQ(stream.stats().completed.value(), 9u);
  EXPECT_TRUE(stream.stats().conserved());
}

TEST(BufferPool, RefusesNonsenseAndHandsOutEachSlotOnce) {
  EXPECT_FALSE(lfr::hal::BufferPool::create(0, 16));
  EXPECT_FALSE(lfr::hal::BufferPool::create(4, 0));
  auto pool = lfr::hal::BufferPool::create(3, 100).value();
  const std::size_t a = pool.acquire().value();
  const std::size_t b = pool.acquire().value();
  const std::size_t c = pool.acquire().value();
  EXPECT_NE(a, b);
  EXPECT_NE(b, c);
  EXPECT_FALSE(pool.acquire());
  EXPECT_EQ(pool.buffer(a).size(), 100u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(pool.buffer(b).data()) % 64, 0u);
  ASSERT_TRUE(pool.release(b));
  EXPECT_FALSE(pool.release(b));
  EXPECT_FALSE(pool.release(7));
  EXPECT_EQ(pool.available(), 1u);
}

}  // namespace tof_stream_test
}  // namespace
