#include "lfr/recog/sift/octave_pyramid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "lfr/recog/prestage/colour_feature.hpp"

namespace {

using lfr::recog::OctavePyramid;

// The straightforward reference: the full 5 x 5 binomial kernel at every even pixel, the
// image's edge repeated outside it.
std::vector<float> reference_reduce(const std::vector<float>& in, int w, int h, int c) {
  const float taps[5] = {1, 4, 6, 4, 1};
  std::vector<float> out(std::size_t(w / 2) * std::size_t(h / 2) * std::size_t(c));
  for (int y = 0; y < h / 2; ++y) {
    for (int x = 0; x < w / 2; ++x) {
      for (int ch = 0; ch < c; ++ch) {
        double sum = 0;
        for (int j = -2; j <= 2; ++j) {
          for (int i = -2; i <= 2; ++i) {
            const int sx = std::clamp(2 * x + i, 0, w - 1);
            const int sy = std::clamp(2 * y + j, 0, h - 1);
            sum += taps[i + 2] * taps[j + 2] * in[(std::size_t(sy) * w + sx) * c + ch];
          }
        }
        out[(std::size_t(y) * (w / 2) + x) * c + ch] = float(sum / 256.0);
      }
    }
  }
  return out;
}

TEST(OctavePyramid, Rgb8MatchesTheReferenceAtEveryLevel) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 255);
  const int w = 45;  // odd sizes: floor halving and edge handling
  const int h = 38;
  const std::size_t stride = w * 3 + 7;  // padded rows
  std::vector<std::uint8_t> image(stride * h);
  for (auto& b : image) {
    b = std::uint8_t(byte(rng));
  }
  auto pyramid = OctavePyramid::create(64, 64, 6, 3).value();
  ASSERT_TRUE(pyramid.build_rgb8(image.data(), w, h, stride));
  EXPECT_EQ(pyramid.levels(), 6);  // 45x38 -> 22x19 -> 11x9 -> 5x4 -> 2x2 -> 1x1
  std::vector<float> expected;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w * 3; ++x) {
      expected.push_back(float(image[y * stride + x]));
    }
  }
  int lw = w;
  int lh = h;
  for (int l = 0; l < pyramid.levels(); ++l) {
    const auto level = pyramid.level(l);
    ASSERT_EQ(int(level.width), lw);
    ASSERT_EQ(int(level.height), lh);
    for (std::size_t i = 0; i < expected.size(); ++i) {
      ASSERT_NEAR(level.data[i], expected[i], 1e-3f) << "level " << l << " value " << i;
    }
    expected = reference_reduce(expected, lw, lh, 3);
    lw /= 2;
    lh /= 2;
  }
  EXPECT_EQ(pyramid.level(6).data, nullptr);
}

TEST(OctavePyramid, GreyMatchesTheReferenceAndStopsAtOnePixel) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> value(-1.0f, 1.0f);
  const int w = 64;
  const int h = 16;
  std::vector<float> image(std::size_t(w) * h);
  for (auto& v : image) {
    v = value(rng);
  }
  auto pyramid = OctavePyramid::create(64, 64, 16, 1).value();
  ASSERT_TRUE(pyramid.build_grey(image.data(), w, h, w));
  EXPECT_EQ(pyramid.levels(), 5) << "16 rows halve to 1 after 4 reductions";
  const auto expected = reference_reduce(image, w, h, 1);
  const auto l1 = pyramid.level(1);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_NEAR(l1.data[i], expected[i], 1e-5f);
  }
}

TEST(OctavePyramid, KeepsTheMeanOfAFlatImageAndItsFeature) {
  std::vector<std::uint8_t> image(32 * 32 * 3);
  for (std::size_t i = 0; i < image.size(); i += 3) {
    image[i] = 255;
    image[i + 1] = 51;
    image[i + 2] = 0;
  }
  auto pyramid = OctavePyramid::create(32, 32, 4, 3).value();
  ASSERT_TRUE(pyramid.build_rgb8(image.data(), 32, 32, 32 * 3));
  const glm::vec3 f = lfr::recog::mean_rgb(pyramid.level(3));
  EXPECT_NEAR(f.r, 1.0f, 1e-5f);
  EXPECT_NEAR(f.g, 0.2f, 1e-5f);
  EXPECT_NEAR(f.b, 0.0f, 1e-5f);
}

TEST(OctavePyramid, RefusesWhatDoesNotFit) {
  EXPECT_FALSE(OctavePyramid::create(0, 10, 3, 3));
  EXPECT_FALSE(OctavePyramid::create(10, 10, 0, 3));
  EXPECT_FALSE(OctavePyramid::create(10, 10, 3, 2));
  auto rgb = OctavePyramid::create(16, 16, 3, 3).value();
  std::vector<std::uint8_t> image(32 * 32 * 3);
  EXPECT_EQ(rgb.build_rgb8(image.data(), 32, 32, 96).error(), lfr::recog::Error::invalid_input);
  EXPECT_FALSE(rgb.build_rgb8(image.data(), 16, 16, 10)) << "stride shorter than a row";
  EXPECT_FALSE(rgb.build_rgb8(nullptr, 16, 16, 48));
  std::vector<float> grey(256);
  EXPECT_FALSE(rgb.build_grey(grey.data(), 16, 16, 16)) << "made for three channels";
  EXPECT_TRUE(rgb.build_rgb8(image.data(), 16, 16, 48));
}

}  // namespace
