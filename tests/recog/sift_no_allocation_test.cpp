// SIFT allocates nothing per frame (runtime rule: no heap after start), with and without the
// upsampled octave, a mask, a budget that truncates and worker threads.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lfr/recog/sift/sift.hpp"
#include "lfr/testing/allocation_guard.hpp"

namespace {

std::vector<std::uint8_t> textured_frame(int seed) {
  std::vector<std::uint8_t> img(160 * 120);
  for (std::size_t y = 0; y < 120; ++y) {
    for (std::size_t x = 0; x < 160; ++x) {
      const double v = 128 + 60 * std::sin(0.21 * double(x) + seed) * std::cos(0.17 * double(y)) +
                       40 * std::sin(0.05 * double(x * y) / 7.0);
      img[y * 160 + x] = std::uint8_t(std::lround(std::max(0.0, std::min(255.0, v))));
    }
  }
  return img;
}

TEST(SiftRealTime, FramesAllocateNothing) {
  for (const int setting : {0, 1, 2}) {
    const bool upsample = setting != 0;
    // init
    lfr::recog::SiftOptions options;
    options.upsample = upsample;
    options.threads = setting == 2 ? 2 : 1;  // the worker threads allocate nothing either
    auto sift = lfr::recog::Sift::create(160, 120, 64, options).value();
    std::vector<std::vector<std::uint8_t>> frames;
    for (int f = 0; f < 4; ++f) {
      frames.push_back(textured_frame(f));
    }
    std::vector<std::uint8_t> mask(160 * 120, 1);
    for (std::size_t i = 0; i < 160 * 40; ++i) {
      mask[i] = 0;
    }
    // start
    lfr::testing::AllocationGuard guard;
    std::size_t total = 0;
    bool truncated = false;
    for (int f = 0; f < 12; ++f) {
      const auto& img = frames[std::size_t(f) % frames.size()];
      const lfr::recog::GreyView<std::uint8_t> view{img.data(), 160, 120, 160};
      const auto stats =
          (f % 2 == 0)
              ? sift.extract(view)
              : sift.extract(view, lfr::recog::GreyView<std::uint8_t>{mask.data(), 160, 120, 160});
      ASSERT_TRUE(stats);
      total += stats->keypoints;
      truncated = truncated || stats->truncated;
    }
    EXPECT_EQ(guard.allocations(), 0u) << setting;
    EXPECT_GT(total, 40u);
    EXPECT_TRUE(truncated);
  }
}

}  // namespace
