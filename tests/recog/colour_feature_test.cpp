// The paper's pre-stage feature read both ways: the whole reduced image's mean colour, and
// its object pixels' (brighter than the dark background) alone.
#include "lfr/recog/prestage/colour_feature.hpp"

#include <gtest/gtest.h>

#include <array>

namespace {

using lfr::recog::PrestageFeature;

// A 4x4 RGB level: background (10, 10, 10), with a 2x2 object of (200, 100, 50).
struct Level {
  std::array<float, 4 * 4 * 3> data{};
  Level() {
    for (std::size_t i = 0; i < 16; ++i) {
      const std::size_t x = i % 4;
      const std::size_t y = i / 4;
      const bool object = x >= 1 && x <= 2 && y >= 1 && y <= 2;
      data[i * 3] = object ? 200.0f : 10.0f;
      data[i * 3 + 1] = object ? 100.0f : 10.0f;
      data[i * 3 + 2] = object ? 50.0f : 10.0f;
    }
  }
  [[nodiscard]] lfr::recog::PyramidLevel view() const { return {data.data(), 4, 4, 3}; }
};

void expect_near(const glm::vec3& a, const glm::vec3& b) {
  EXPECT_NEAR(a.r, b.r, 1e-6f);
  EXPECT_NEAR(a.g, b.g, 1e-6f);
  EXPECT_NEAR(a.b, b.b, 1e-6f);
}

TEST(ColourFeature, ImageMeanAveragesEveryPixel) {
  const Level level;
  const glm::vec3 expected = (4.0f * glm::vec3(200, 100, 50) + 12.0f * glm::vec3(10)) / 16.0f;
  expect_near(lfr::recog::mean_rgb(level.view()), expected / 255.0f);
  expect_near(lfr::recog::prestage_feature(level.view(), PrestageFeature::image_mean),
              expected / 255.0f);
}

TEST(ColourFeature, ObjectMeanAveragesOnlyTheObjectsPixels) {
  const Level level;
  expect_near(lfr::recog::object_mean_rgb(level.view()), glm::vec3(200, 100, 50) / 255.0f);
  expect_near(lfr::recog::prestage_feature(level.view(), PrestageFeature::object_mean),
              glm::vec3(200, 100, 50) / 255.0f);
  // The object's size no longer matters: only its colour does.
  Level bigger;
  for (std::size_t i = 0; i < 16; ++i) {
    if (i % 4 != 3) {
      bigger.data[i * 3] = 200.0f;
      bigger.data[i * 3 + 1] = 100.0f;
      bigger.data[i * 3 + 2] = 50.0f;
    }
  }
  expect_near(lfr::recog::object_mean_rgb(bigger.view()), glm::vec3(200, 100, 50) / 255.0f);
  EXPECT_GT(lfr::recog::mean_rgb(bigger.view()).r, lfr::recog::mean_rgb(level.view()).r);
}

TEST(ColourFeature, AnObjectAsDarkAsTheBackgroundFallsBackToTheImageMean) {
  const Level level;
  expect_near(lfr::recog::object_mean_rgb(level.view(), 250.0f),
              lfr::recog::mean_rgb(level.view()));
}

TEST(ColourFeature, RefusesLevelsThatAreNotRgb) {
  const Level level;
  const lfr::recog::PyramidLevel grey{level.data.data(), 4, 4, 1};
  expect_near(lfr::recog::object_mean_rgb(grey), glm::vec3(0.0f));
  expect_near(lfr::recog::mean_rgb({nullptr, 0, 0, 3}), glm::vec3(0.0f));
}

}  // namespace
