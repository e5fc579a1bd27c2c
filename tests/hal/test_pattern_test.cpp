// The self-checking test pattern and GVSP block-id arithmetic used by the GigE tests.
#include "lfr/hal/sim/test_pattern.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "lfr/hal/gige/gvsp_block_id.hpp"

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

TEST(GvspGapCounter, SkippedIdsAreRefusedFramesAsFarAsUnderrunsRoseElseLost) {
  lfr::hal::GvspGapCounter c;
  EXPECT_EQ(c.on_buffer(100, true, 0).lost, 0u);  // the first frame: nothing to compare with
  auto g = c.on_buffer(104, true, 0);             // three skipped, no underrun: lost
  EXPECT_EQ(g.lost, 3u);
  EXPECT_EQ(g.no_buffer, 0u);
  g = c.on_buffer(110, true, 2);  // five skipped, two refused (underruns count packets, too)
  EXPECT_EQ(g.no_buffer, 2u);
  EXPECT_EQ(g.lost, 3u);
  g = c.on_buffer(112, true, 900);
  EXPECT_EQ(g.no_buffer, 1u);
  EXPECT_EQ(g.lost, 0u);
}

// What CI once met: the consumer held every buffer, got them back halfway through a frame,
// and Aravis delivered that frame (no leader seen: it kept its buffer's old id) timed out,
// before the next complete one.
TEST(GvspGapCounter, AFailedFrameWithAStaleIdIsTakenOffTheNextGap) {
  lfr::hal::GvspGapCounter c;
  for (std::uint64_t block = 65401; block <= 65403; ++block) {
    const auto g = c.on_buffer(block, true, 0);
    EXPECT_EQ(g.no_buffer + g.lost, 0u) << "block " << block;
  }
  auto g = c.on_buffer(65401, false, 3420);  // stale: the buffer's previous frame
  EXPECT_EQ(g.no_buffer + g.lost, 0u);
  g = c.on_buffer(65421, true, 3617);  // 65404..65420 skipped, one of them the failed frame
  EXPECT_EQ(g.no_buffer, 16u);
  EXPECT_EQ(g.lost, 0u);
  // A failed frame whose id does follow is placed like any other.
  g = c.on_buffer(65423, false, 3617);
  EXPECT_EQ(g.lost, 1u);
  g = c.on_buffer(2, true, 3617);  // across the wrap: 65424..65535, 1
  EXPECT_EQ(g.lost, 113u);
}

TEST(GvspGapCounter, ACompleteFrameWithAnIdFarAwayStartsAfresh) {
  lfr::hal::GvspGapCounter c;
  EXPECT_EQ(c.on_buffer(5000, true, 0).lost, 0u);
  auto g = c.on_buffer(3, true, 10);  // the device restarted its count
  EXPECT_EQ(g.no_buffer + g.lost, 0u);
  g = c.on_buffer(5, true, 10);
  EXPECT_EQ(g.lost, 1u);
  c.reset();
  g = c.on_buffer(9, true, 0);
  EXPECT_EQ(g.no_buffer + g.lost, 0u);
}

}  // namespace
