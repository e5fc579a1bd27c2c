#include "lfr/recog/prestage/histogram_prestage.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

namespace {

using lfr::recog::Candidate;
using lfr::recog::ColourHistogram;
using lfr::recog::HistogramPrestage;
using lfr::recog::TrainingView;

// A 60 x 60 image: black background with a square of `a` on its left half and `b` on its
// right half (`share` of the square's columns are `a`).
std::vector<std::uint8_t> two_colour(std::array<std::uint8_t, 3> a, std::array<std::uint8_t, 3> b,
                                     float share = 0.5f) {
  std::vector<std::uint8_t> img(60 * 60 * 3, 0);
  for (int y = 15; y < 45; ++y) {
    for (int x = 15; x < 45; ++x) {
      const auto& c = float(x - 15) < share * 30.0f ? a : b;
      for (int ch = 0; ch < 3; ++ch) {
        img[(y * 60 + x) * 3 + ch] = c[std::size_t(ch)];
      }
    }
  }
  return img;
}

ColourHistogram histogram(const std::vector<std::uint8_t>& img) {
  return ColourHistogram::compute(img.data(), 60, 60, 180).value();
}

float mass(const ColourHistogram& h) {
  float s = 0;
  for (std::uint16_t i = 0; i < h.used_count; ++i) {
    s += h.root[h.used[i]] * h.root[h.used[i]];
  }
  return s;
}

TEST(ColourHistogram, CountsTheObjectNotTheBackgroundAndSplitsAtBinEdges) {
  // Bin centres sit at 15.5, 47.5, ..., 239.5: values beyond the outer centres belong to
  // the outer bins alone; 63 is 15.5 / 32 of the way from bin 1's centre to bin 2's.
  const auto outer = histogram(two_colour({250, 5, 250}, {250, 5, 250}));
  EXPECT_EQ(outer.used_count, 1) << "a colour beyond the outer bin centres votes for one bin";
  EXPECT_NEAR(mass(outer), 1.0f, 1e-5f);
  EXPECT_EQ(outer.pixels, 100u) << "the 30 x 30 square, every third pixel and row; not the black";
  const auto edge = histogram(two_colour({63, 5, 250}, {63, 5, 250}));
  ASSERT_EQ(edge.used_count, 2);
  EXPECT_NEAR(edge.root[edge.used[0]], std::sqrt(1.0f - 15.5f / 32.0f), 1e-5f);
  EXPECT_NEAR(edge.root[edge.used[1]], std::sqrt(15.5f / 32.0f), 1e-5f);
  EXPECT_NEAR(mass(edge), 1.0f, 1e-5f);
  EXPECT_NEAR(outer.similarity(outer), 1.0f, 1e-5f);
  EXPECT_NEAR(outer.similarity(edge), 0.0f, 1e-6f) << "no bin in common";
  const auto black = histogram(std::vector<std::uint8_t>(60 * 60 * 3, 5));
  EXPECT_EQ(black.pixels, 0u);
  EXPECT_EQ(black.used_count, 0);
  EXPECT_FALSE(ColourHistogram::compute(nullptr, 60, 60, 180));
  const std::vector<std::uint8_t> img(60 * 60 * 3);
  EXPECT_FALSE(ColourHistogram::compute(img.data(), 0, 60, 180));
  EXPECT_FALSE(ColourHistogram::compute(img.data(), 60, 60, 100)) << "stride shorter than a row";
}

// Three "objects", each seen at two yaws with a different mix of its two colours.
std::vector<TrainingView> training() {
  const std::array<std::array<std::uint8_t, 3>, 6> colours = {{{200, 30, 30},
                                                               {230, 200, 40},
                                                               {30, 160, 40},
                                                               {40, 60, 220},
                                                               {220, 220, 220},
                                                               {120, 60, 20}}};
  std::vector<TrainingView> views;
  for (std::uint16_t obj = 0; obj < 3; ++obj) {
    for (std::uint16_t yaw : {0, 90}) {
      const float share = yaw == 0 ? 0.8f : 0.2f;
      views.push_back({histogram(two_colour(colours[obj * 2], colours[obj * 2 + 1], share)),
                       std::uint16_t(10 + obj), yaw});
    }
  }
  return views;
}

TEST(HistogramPrestage, RanksTheRightClassFirstWithItsYaw) {
  auto model = HistogramPrestage::train(training()).value();
  EXPECT_EQ(model.classes(), 3u);
  EXPECT_EQ(model.views(), 6u + 3u)
      << "one midway view between each class's two yaws (not the 270-degree way round)";
  std::array<Candidate, 5> top{};
  // Object 11 (green + blue), seen mostly blue: like its view at 90 degrees.
  const auto n = model.classify(histogram(two_colour({30, 160, 40}, {40, 60, 220}, 0.15f)), top);
  ASSERT_EQ(n, 3u) << "no more candidates than classes";
  EXPECT_EQ(top[0].class_id, 11);
  EXPECT_EQ(top[0].yaw, 90);
  EXPECT_GT(top[0].score, 0.95f);
  EXPECT_GE(top[0].score, top[1].score);
  EXPECT_GE(top[1].score, top[2].score);
  // Halfway between its two training views: the midway view wins, with the midway yaw.
  model.classify(histogram(two_colour({200, 30, 30}, {230, 200, 40}, 0.5f)), top);
  EXPECT_EQ(top[0].class_id, 10);
  EXPECT_EQ(top[0].yaw, 45);
  std::array<Candidate, 1> one{};
  EXPECT_EQ(model.classify(histogram(two_colour({220, 220, 220}, {120, 60, 20})), one), 1u);
  EXPECT_EQ(one[0].class_id, 12);
}

TEST(HistogramPrestage, RefusesNoViews) {
  EXPECT_FALSE(HistogramPrestage::train({}));
}

}  // namespace
