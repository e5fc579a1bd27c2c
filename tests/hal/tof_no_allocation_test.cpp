// The ToF real-time path allocates nothing per frame: parsing, decoding (with undistortion
// and the flying-pixel filter), the stream with its pool and accounting and, for the HIL
// runner, the simulator.
#include <gtest/gtest.h>

#include <vector>

#include "lfr/hal/sim/tof_simulator.hpp"
#include "lfr/hal/tof/tof_decoder.hpp"
#include "lfr/hal/tof/tof_stream.hpp"
#include "lfr/testing/allocation_guard.hpp"

namespace {

TEST(TofRealTime, FramesAllocateNothing) {
  constexpr std::uint16_t kW = 64;
  constexpr std::uint16_t kH = 48;
  constexpr std::size_t kN = std::size_t{kW} * kH;
  // init
  auto sim = lfr::hal::TofSimulator::create({}, kW, kH).value();
  lfr::hal::TofDecoderConfig config;
  config.width = kW;
  config.height = kH;
  config.intrinsics = {60.0f, 60.0f, 31.5f, 23.5f};
  config.distortion.k1 = -0.2f;
  auto dec = lfr::hal::TofDecoder::create(config).value();
  std::vector<std::uint8_t> bytes(sim.frame_bytes());
  std::vector<float> distance(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    distance[i] = (i % kW) < kW / 2 ? 1.0f : 2.5f;  // a depth edge for the filter
  }
  const std::vector<float> reflectance(kN, 0.6f);
  std::vector<float> depth(kN);
  std::vector<float> amplitude(kN);
  std::vector<float> intensity(kN);
  // start
  lfr::testing::AllocationGuard guard;
  std::size_t valid = 0;
  for (std::uint32_t f = 0; f < 50; ++f) {
    lfr::hal::TofFrameHeader stamp;
    stamp.sequence = f;
    ASSERT_TRUE(sim.synthesise(distance, reflectance, stamp, bytes));
    const auto frame = lfr::hal::parse_tof_frame(bytes);
    ASSERT_TRUE(frame);
    const auto stats = dec.decode(*frame, {depth, amplitude, intensity});
    ASSERT_TRUE(stats);
    valid += stats->valid;
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GT(valid, 50u * kN / 2);
}

TEST(TofRealTime, StreamingAllocatesNothing) {
  constexpr std::uint16_t kW = 48;
  constexpr std::uint16_t kH = 32;
  auto sim = lfr::hal::TofSimulator::create({}, kW, kH).value();
  lfr::hal::TofStreamConfig config;
  config.decoder.width = kW;
  config.decoder.height = kH;
  config.decoder.intrinsics = {40.0f, 40.0f, 23.5f, 15.5f};
  config.buffers = 2;
  auto stream = lfr::hal::TofStream::create(config).value();
  std::vector<std::uint8_t> bytes(sim.frame_bytes());
  const std::vector<float> distance(std::size_t{kW} * kH, 1.5f);
  const std::vector<float> reflectance(std::size_t{kW} * kH, 0.5f);
  lfr::testing::AllocationGuard guard;
  for (std::uint32_t f = 0; f < 100; ++f) {
    lfr::hal::TofFrameHeader stamp;
    stamp.sequence = f + f / 10;  // a frame lost every ten
    ASSERT_TRUE(sim.synthesise(distance, reflectance, stamp, bytes));
    if (f % 7 == 3) {
      bytes[200] ^= 1;  // now and then a corrupted transfer
    }
    const auto frame = stream.on_transfer(bytes, lfr::from_ns(f));
    if (frame) {
      ASSERT_TRUE(stream.release(*frame));
    }
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_TRUE(stream.stats().conserved());
  EXPECT_GT(stream.stats().dropped_for(lfr::hal::DropReason::sequence_gap), 0u);
  EXPECT_GT(stream.stats().dropped_for(lfr::hal::DropReason::bad_checksum), 0u);
}

}  // namespace
