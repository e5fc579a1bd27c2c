// The analysis-by-synthesis objective on images worked out by hand.
#include "lfr/lf/render/view_comparison.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using lfr::lf::compare_view;
using lfr::lf::Dissimilarity;
using lfr::lf::Error;
using lfr::lf::Intrinsics;

constexpr Intrinsics kTwoByTwo{1.0f, 1.0f, 1.0f, 1.0f, 2, 2};

struct Rendered {
  // Pixel 0: white at 1 m; pixel 1: black at 2 m; pixels 2 and 3: not covered.
  std::vector<std::uint8_t> rgb{255, 255, 255, 0, 0, 0, 9, 9, 9, 9, 9, 9};
  std::vector<float> depth{1.0f, 2.0f, 7.0f, 7.0f};  // uncovered pixels' values never count
  std::vector<std::uint8_t> mask{255, 255, 0, 0};
  lfr::lf::ViewBuffers buffers() { return {rgb, depth, mask}; }
};

const std::vector<std::uint8_t> kWhite(12, 255);
const std::vector<float> kObservedDepth{1.1f, 0.0f, 1.0f, 0.0f};
const std::vector<std::uint8_t> kObservedMask{1, 0, 1, 0};

TEST(ViewComparison, ComparesWhereTheCandidateCoversTheObject) {
  Rendered r;
  const Dissimilarity d =
      compare_view(kTwoByTwo, r.buffers(), {kWhite, kObservedDepth, {}}).value();
  EXPECT_EQ(d.pixels, 2u);
  EXPECT_NEAR(d.intensity_ssd, 1.0, 1e-9);  // white on white, black on white
  EXPECT_EQ(d.depth_pixels, 1u);
  EXPECT_NEAR(d.depth_ssd, 0.01, 1e-7);  // 1.0 against 1.1
  EXPECT_EQ(d.depth_missing, 1u);        // 2 m rendered where the camera saw nothing
}

TEST(ViewComparison, AnObservedMaskMakesTheCandidatePayForWhatItMisses) {
  Rendered r;
  const Dissimilarity d =
      compare_view(kTwoByTwo, r.buffers(), {kWhite, kObservedDepth, kObservedMask}).value();
  EXPECT_EQ(d.pixels, 3u);                  // pixel 2: object observed, not rendered
  EXPECT_NEAR(d.intensity_ssd, 2.0, 1e-9);  // ... background (0) against white (1)
  EXPECT_EQ(d.depth_missing, 2u);
  // (2 + 1e4 * (0.01 + 2 * 0.05^2)) / 3
  EXPECT_NEAR(d.score(), (2.0 + 1e4 * 0.015) / 3.0, 1e-4);
}

TEST(ViewComparison, WithoutObservedDepthOnlyIntensityCounts) {
  Rendered r;
  const Dissimilarity d = compare_view(kTwoByTwo, r.buffers(), {kWhite, {}, {}}).value();
  EXPECT_EQ(d.depth_pixels + d.depth_missing, 0u);
  EXPECT_NEAR(d.score(), 0.5, 1e-9);
}

TEST(ViewComparison, NothingToCompareIsInfinitelyFarAndSumsAdd) {
  Rendered r;
  r.mask.assign(4, 0);
  const Dissimilarity empty = compare_view(kTwoByTwo, r.buffers(), {kWhite, {}, {}}).value();
  EXPECT_EQ(empty.pixels, 0u);
  EXPECT_TRUE(std::isinf(empty.score()));
  Dissimilarity a{1.0, 0.5, 2, 1, 1};
  a += Dissimilarity{2.0, 0.25, 3, 2, 0};
  EXPECT_EQ(a.pixels, 5u);
  EXPECT_DOUBLE_EQ(a.intensity_ssd, 3.0);
  EXPECT_DOUBLE_EQ(a.depth_ssd, 0.75);
  EXPECT_EQ(a.depth_pixels, 3u);
  EXPECT_EQ(a.depth_missing, 1u);
}

TEST(ViewComparison, RefusesBuffersOfTheWrongSize) {
  Rendered r;
  const std::vector<std::uint8_t> short_rgb(11, 0);
  EXPECT_EQ(compare_view(kTwoByTwo, r.buffers(), {short_rgb, {}, {}}).error(),
            Error::invalid_argument);
  const std::vector<float> one_depth{0.0f};
  EXPECT_EQ(compare_view(kTwoByTwo, r.buffers(), {kWhite, one_depth, {}}).error(),
            Error::invalid_argument);
  const std::vector<std::uint8_t> one_mask{1};
  EXPECT_EQ(compare_view(kTwoByTwo, r.buffers(), {kWhite, {}, one_mask}).error(),
            Error::invalid_argument);
  EXPECT_EQ(compare_view(kTwoByTwo, {r.rgb, r.depth, {}}, {kWhite, {}, {}}).error(),
            Error::invalid_argument);  // the rendered mask is required
  EXPECT_EQ(compare_view(kTwoByTwo, {r.rgb, {}, r.mask}, {kWhite, kObservedDepth, {}}).error(),
            Error::invalid_argument);  // depth to compare needs rendered depth
  EXPECT_EQ(compare_view({}, r.buffers(), {kWhite, {}, {}}).error(), Error::invalid_argument);
}

}  // namespace
