// Finding the object without depth: the colour silhouette from the ROI's surroundings, on
// frames rendered from the mesh (a black background, and one of noise that explains
// nothing), and the depth foreground beside it.
#include <gtest/gtest.h>

#include <random>

#include "pose/recogniser_state.hpp"
#include "recognition_fixture.hpp"

namespace {

using lfr::testing::rotation_of;

struct Found {
  lfr::recog::detail::Found found;
  std::vector<std::uint8_t> foreground;
};

Found find(const lfr::testing::RecognitionFixture::Frame& frame, std::span<const std::uint8_t> rgb,
           bool depth, bool colour_mask) {
  auto& fx = lfr::testing::shared_recognition_fixture();
  lfr::recog::RecogniserFrame f;
  f.k = fx.k;
  f.rgb = rgb;
  if (depth) {
    f.depth = frame.image.depth;
  }
  f.roi = frame.roi;
  Found out;
  out.foreground.resize(fx.k.pixels());
  std::vector<float> scratch(fx.k.pixels() / 4 + 1);
  std::vector<std::uint32_t> counts(fx.k.width + fx.k.height);
  out.found =
      lfr::recog::detail::find_object(f, 0.07f, colour_mask, scratch, counts, out.foreground);
  return out;
}

double iou(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  std::size_t both = 0;
  std::size_t either = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    both += a[i] != 0 && b[i] != 0 ? 1U : 0U;
    either += a[i] != 0 || b[i] != 0 ? 1U : 0U;
  }
  return either == 0 ? 0.0 : double(both) / double(either);
}

TEST(ObjectFinder, DepthWithNothingInRangeFindsNoObject) {
  auto& fx = lfr::testing::shared_recognition_fixture();
  const std::vector<std::uint8_t> black(3 * fx.k.pixels(), 0);
  const std::vector<float> nothing(fx.k.pixels(), 0.0f);
  lfr::recog::RecogniserFrame f;
  f.k = fx.k;
  f.rgb = black;
  f.depth = nothing;
  std::vector<std::uint8_t> foreground(fx.k.pixels());
  std::vector<float> scratch(fx.k.pixels() / 4 + 1);
  std::vector<std::uint32_t> counts(fx.k.width + fx.k.height);
  const auto found = lfr::recog::detail::find_object(f, 0.07f, true, scratch, counts, foreground);
  EXPECT_EQ(found.roi.width, 0);
  EXPECT_FALSE(found.has_mask);
}

TEST(ObjectFinder, ColourSilhouetteOnAPlainBackgroundIsTheObjects) {
  auto& fx = lfr::testing::shared_recognition_fixture();
  const auto truth = fx.pose_at(rotation_of(70.0f, {1, 1, 0}), 150.0f, 130.0f, 0.4f);
  const auto frame = fx.frame(truth);
  const Found f = find(frame, frame.image.rgb, false, true);
  ASSERT_TRUE(f.found.has_mask);
  EXPECT_GT(iou(f.foreground, frame.image.mask), 0.9);
  // Switched off: no mask, as before.
  EXPECT_FALSE(find(frame, frame.image.rgb, false, false).found.has_mask);
  // Depth wins over colour: its foreground is the object too.
  const Found d = find(frame, frame.image.rgb, true, true);
  ASSERT_TRUE(d.found.has_mask);
  EXPECT_GT(iou(d.foreground, frame.image.mask), 0.95);
  EXPECT_GT(d.found.median_depth, 0.3f);
}

TEST(ObjectFinder, NoColourSilhouetteWhereTheSurroundingsExplainNothing) {
  auto& fx = lfr::testing::shared_recognition_fixture();
  const auto truth = fx.pose_at(rotation_of(20.0f, {0, 1, 0}), 160.0f, 120.0f, 0.4f);
  const auto frame = fx.frame(truth);
  // Every colour everywhere: the ring's colours are as common inside the ROI as outside.
  std::vector<std::uint8_t> noise(frame.image.rgb.size());
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::uint8_t& v : noise) {
    v = static_cast<std::uint8_t>(byte(rng));
  }
  EXPECT_FALSE(find(frame, noise, false, true).found.has_mask);
  // Without a ROI there is no ring to learn the background from.
  lfr::recog::RecogniserFrame f;
  f.k = fx.k;
  f.rgb = frame.image.rgb;
  std::vector<std::uint8_t> fg(fx.k.pixels());
  std::vector<float> scratch(fx.k.pixels() / 4 + 1);
  std::vector<std::uint32_t> counts(fx.k.width + fx.k.height);
  EXPECT_FALSE(lfr::recog::detail::find_object(f, 0.07f, true, scratch, counts, fg).has_mask);
}

}  // namespace
