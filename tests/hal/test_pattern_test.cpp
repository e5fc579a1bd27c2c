// The self-checking test pattern and GVSP block-id arithmetic used by the GigE tests.
#include "lfr/hal/test_pattern.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "lfr/hal/gvsp_block_id.hpp"

namespace {

using lfr::hal::PixelFormat;

TEST(TestPattern, AFilledFrameChecksAsItsIndex) {
  for (const PixelFormat f : {PixelFormat::mono8, PixelFormat::rgb8, PixelFormat::mono16}) {
    std::vector<std::byte> image(64 * 48 * bytes_per_pixel(f));
    lfr::hal::fill_test_pattern(image, 64, 48, f, 123456789);
    EXPECT_EQ(lfr::hal::check_test_pattern(image, 64, 48, f), 123456789u) << name(f);
  }
}

TEST(TestPattern, ASingleWrongByteFailsTheCheck) {
  std::vector<std::byte> image(32 * 16);
  lfr::hal::fill_test_pattern(image, 32, 16, PixelFormat::mono8, 5);
  for (const std::size_t at : {std::size_t{9}, std::size_t{100}, image.size() - 1}) {
    auto broken = image;
    broken[at] ^= std::byte{1};
    EXPECT_FALSE(lfr::hal::check_test_pattern(broken, 32, 16, PixelFormat::mono8)) << at;
  }
  // A packet of zeros where data should be (what a lost, unresent packet leaves).
  auto zeroed = image;
  std::fill(zeroed.begin() + 200, zeroed.begin() + 300, std::byte{0});
  EXPECT_FALSE(lfr::hal::check_test_pattern(zeroed, 32, 16, PixelFormat::mono8));
}

TEST(TestPattern, TooSmallABufferIsNotAFrame) {
  std::vector<std::byte> image(10);
  EXPECT_FALSE(lfr::hal::check_test_pattern(image, 32, 16, PixelFormat::mono8));
}

TEST(GvspBlockId, ConsecutiveIdsMissNothingAndGapsCountTheMissing) {
  EXPECT_EQ(lfr::hal::gvsp_frames_between(1, 2), 0u);
  EXPECT_EQ(lfr::hal::gvsp_frames_between(10, 14), 3u);
}

TEST(GvspBlockId, IdsWrapFrom65535ToOneSkippingZero) {
  EXPECT_EQ(lfr::hal::gvsp_frames_between(65535, 1), 0u);
  EXPECT_EQ(lfr::hal::gvsp_frames_between(65534, 2), 2u);
}

TEST(GvspBlockId, BackwardsOrHugeStepsAreARestartNotLoss) {
  EXPECT_FALSE(lfr::hal::gvsp_frames_between(500, 3));
  EXPECT_FALSE(lfr::hal::gvsp_frames_between(7, 7));
  EXPECT_FALSE(lfr::hal::gvsp_frames_between(1, 30000));
  EXPECT_FALSE(lfr::hal::gvsp_frames_between(0, 1));
  EXPECT_FALSE(lfr::hal::gvsp_frames_between(1, 70000));
}

}  // namespace
