// The two-stage classifier allocates nothing per image (runtime rule: no heap after start).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "lfr/platform/steady_clock.hpp"
#include "lfr/recog/match/two_stage_classifier.hpp"
#include "lfr/testing/allocation_guard.hpp"

// Named, as the unity build puts other tests' helpers beside these.
namespace two_stage_no_allocation_test {
namespace {

constexpr std::uint32_t kSize = 96;
constexpr std::size_t kRowBytes = std::size_t{kSize} * 3;

// A textured disk in `colour` on black: random Gaussian blobs, turned by `degrees`.
std::vector<std::uint8_t> render(std::uint32_t seed, const float (&colour)[3], float degrees) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> position(-34.0f, 34.0f);
  std::uniform_real_distribution<float> radius(2.0f, 5.0f);
  std::vector<float> blobs;  // x, y, radius, amplitude
  for (int i = 0; i < 40; ++i) {
    blobs.insert(blobs.end(),
                 {position(rng), position(rng), radius(rng), i % 2 == 0 ? 0.45f : -0.45f});
  }
  const float a = degrees * 3.14159265f / 180.0f;
  const float c = std::cos(a);
  const float s = std::sin(a);
  std::vector<std::uint8_t> rgb(std::size_t{kSize} * kSize * 3);
  for (std::uint32_t v = 0; v < kSize; ++v) {
    for (std::uint32_t u = 0; u < kSize; ++u) {
      const float du = float(u) - 0.5f * (kSize - 1);
      const float dv = float(v) - 0.5f * (kSize - 1);
      const float x = c * du + s * dv;
      const float y = -s * du + c * dv;
      float value = 0.0f;
      if (x * x + y * y < 40.0f * 40.0f) {
        value = 0.5f;
        for (std::size_t b = 0; b < blobs.size(); b += 4) {
          const float dx = x - blobs[b];
          const float dy = y - blobs[b + 1];
          value +=
              blobs[b + 3] * std::exp(-(dx * dx + dy * dy) / (2.0f * blobs[b + 2] * blobs[b + 2]));
        }
        value = std::clamp(value, 0.2f, 1.0f);
      }
      for (std::size_t k = 0; k < 3; ++k) {
        rgb[(std::size_t{v} * kSize + u) * 3 + k] =
            static_cast<std::uint8_t>(std::lround(255.0f * value * colour[k]));
      }
    }
  }
  return rgb;
}

std::vector<std::uint8_t> grey_of(const std::vector<std::uint8_t>& rgb) {
  std::vector<std::uint8_t> grey(rgb.size() / 3);
  for (std::size_t i = 0; i < grey.size(); ++i) {
    grey[i] = static_cast<std::uint8_t>(
        (9798U * rgb[3 * i] + 19235U * rgb[3 * i + 1] + 3735U * rgb[3 * i + 2] + 16384U) >> 15U);
  }
  return grey;
}

TEST(TwoStageRealTime, FiftyImagesAllocateNothing) {
  // init: 3 classes, one view each, and the classifier.
  const float colours[3][3] = {{1.0f, 0.45f, 0.25f}, {0.3f, 1.0f, 0.4f}, {0.35f, 0.45f, 1.0f}};
  auto sift = lfr::recog::Sift::create(kSize, kSize, 800).value();
  std::vector<lfr::recog::TrainingView> views;
  std::vector<lfr::recog::TrainingFeature> features;
  std::vector<lfr::recog::ViewExtent> extents;
  for (std::uint16_t c = 0; c < 3; ++c) {
    const auto rgb = render(30U + c, colours[c], 0.0f);
    views.push_back(
        {lfr::recog::ColourHistogram::compute(rgb.data(), kSize, kSize, kRowBytes).value(), c, 0});
    const auto grey = grey_of(rgb);
    const auto stats = sift.extract({grey.data(), kSize, kSize, kSize}).value();
    extents.push_back({c, 0, float(kSize), float(kSize)});
    for (std::size_t k = 0; k < stats.keypoints; ++k) {
      lfr::recog::TrainingFeature f;
      f.class_id = c;
      f.keypoint = sift.keypoints()[k];
      f.descriptor = sift.descriptors()[k];
      features.push_back(f);
    }
  }
  auto prestage = lfr::recog::HistogramPrestage::train(views).value();
  auto database = lfr::recog::DescriptorDatabase::build(features, extents).value();
  lfr::recog::TwoStageConfig config;
  config.max_width = kSize;
  config.max_height = kSize;
  config.candidates = 2;
  config.ratio = 0.8f;
  config.keypoints = 400;
  const lfr::SteadyClock clock;
  auto classifier =
      lfr::recog::TwoStageClassifier::create(config, prestage, database, clock).value();
  // The queries: each class turned by 15 degrees, RGB; its grey and histogram for the other
  // entry point, and a mask of the whole image.
  std::vector<std::vector<std::uint8_t>> queries;
  std::vector<std::vector<std::uint8_t>> greys;
  std::vector<lfr::recog::ColourHistogram> histograms;
  for (std::uint32_t c = 0; c < 3; ++c) {
    queries.push_back(render(30U + c, colours[c], 15.0f));
    greys.push_back(grey_of(queries.back()));
    histograms.push_back(
        lfr::recog::ColourHistogram::compute(queries.back().data(), kSize, kSize, kRowBytes)
            .value());
  }
  const std::vector<std::uint8_t> mask(std::size_t{kSize} * kSize, 255);
  // start
  lfr::testing::AllocationGuard guard;
  int right = 0;
  int verified = 0;
  for (int image = 0; image < 50; ++image) {
    const std::size_t c = static_cast<std::size_t>(image) % 3;
    const auto r = image % 2 == 0
                       ? classifier.classify({queries[c].data(), kSize, kSize, kRowBytes})
                       : classifier.classify(histograms[c], {greys[c].data(), kSize, kSize, kSize},
                                             {mask.data(), kSize, kSize, kSize});
    ASSERT_TRUE(r);
    right += r->class_id == c ? 1 : 0;
    verified += r->decision == lfr::recog::TwoStageDecision::verified ? 1 : 0;
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(right, 50);
  EXPECT_EQ(verified, 50);
}

}  // namespace
}  // namespace two_stage_no_allocation_test
