#include "lfr/recog/match/two_stage_classifier.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "lfr/platform/steady_clock.hpp"
#include "lfr/testing/named_enum_checks.hpp"

// Named, as the unity build puts other tests' helpers beside these.
namespace two_stage_classifier_test {
namespace {

using lfr::recog::ColourHistogram;
using lfr::recog::DescriptorDatabase;
using lfr::recog::Error;
using lfr::recog::GreyView;
using lfr::recog::HistogramPrestage;
using lfr::recog::PoseHypothesis;
using lfr::recog::RgbView;
using lfr::recog::TwoStageClassifier;
using lfr::recog::TwoStageConfig;
using lfr::recog::TwoStageDecision;

constexpr std::uint32_t kSize = 128;
constexpr std::size_t kRowBytes = std::size_t{kSize} * 3;
constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kObjectRadius = 50.0f;  // the object: a textured disk on black

struct Blob {
  float x;
  float y;
  float radius;
  float amplitude;
};

// A synthetic object: bright and dark Gaussian blobs on a disk of one colour.
struct Texture {
  std::vector<Blob> blobs;
  std::array<float, 3> colour;

  [[nodiscard]] float intensity(float x, float y) const {
    if (x * x + y * y > kObjectRadius * kObjectRadius) {
      return 0.0f;
    }
    float v = 0.5f;
    for (const Blob& b : blobs) {
      const float dx = x - b.x;
      const float dy = y - b.y;
      v += b.amplitude * std::exp(-(dx * dx + dy * dy) / (2.0f * b.radius * b.radius));
    }
    return std::clamp(v, 0.2f, 1.0f);
  }
};

Texture make_texture(std::uint32_t seed, std::array<float, 3> colour, bool plain = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> position(-42.0f, 42.0f);
  std::uniform_real_distribution<float> radius(2.5f, 6.0f);
  std::uniform_real_distribution<float> amplitude(0.25f, 0.5f);
  Texture t{{}, colour};
  for (int i = 0; !plain && i < 45; ++i) {
    const float sign = i % 2 == 0 ? 1.0f : -1.0f;
    t.blobs.push_back({position(rng), position(rng), radius(rng), sign * amplitude(rng)});
  }
  return t;
}

// The texture turned by `degrees` in the image plane and scaled by `scale` about the image's
// centre, RGB8.
std::vector<std::uint8_t> render(const Texture& t, float degrees, float scale) {
  std::vector<std::uint8_t> rgb(std::size_t{kSize} * kSize * 3);
  const float a = degrees * kPi / 180.0f;
  const float c = std::cos(a) / scale;
  const float s = std::sin(a) / scale;
  const float centre = 0.5f * (kSize - 1);
  for (std::uint32_t v = 0; v < kSize; ++v) {
    for (std::uint32_t u = 0; u < kSize; ++u) {
      const float du = float(u) - centre;
      const float dv = float(v) - centre;
      const float value = t.intensity(c * du + s * dv, -s * du + c * dv);
      for (std::size_t k = 0; k < 3; ++k) {
        rgb[(std::size_t{v} * kSize + u) * 3 + k] =
            static_cast<std::uint8_t>(std::lround(255.0f * value * t.colour[k]));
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

RgbView view_of(const std::vector<std::uint8_t>& rgb) {
  return {rgb.data(), kSize, kSize, kRowBytes};
}

GreyView<std::uint8_t> grey_view(const std::vector<std::uint8_t>& grey) {
  return {grey.data(), kSize, kSize, kSize};
}

// Each class a texture seen at yaw 0 (as it is) and yaw 90 (turned in the image plane): the
// pre-stage's histograms and the database's SIFT features of both views.
struct Trained {
  HistogramPrestage prestage;
  DescriptorDatabase database;
};

Trained train(const std::vector<Texture>& classes) {
  auto sift = lfr::recog::Sift::create(kSize, kSize, 1000).value();
  std::vector<lfr::recog::TrainingView> views;
  std::vector<lfr::recog::TrainingFeature> features;
  std::vector<lfr::recog::ViewExtent> extents;
  for (std::uint16_t c = 0; c < std::uint16_t(classes.size()); ++c) {
    for (std::uint16_t v = 0; v < 2; ++v) {
      const auto yaw = static_cast<std::uint16_t>(90 * v);
      const auto rgb = render(classes[c], float(yaw), 1.0f);
      views.push_back(
          {ColourHistogram::compute(rgb.data(), kSize, kSize, kRowBytes).value(), c, yaw});
      const auto grey = grey_of(rgb);
      const auto stats = sift.extract(grey_view(grey)).value();
      extents.push_back({c, v, float(kSize), float(kSize)});
      for (std::size_t k = 0; k < stats.keypoints; ++k) {
        lfr::recog::TrainingFeature f;
        f.class_id = c;
        f.view_id = v;
        f.yaw = yaw;
        f.keypoint = sift.keypoints()[k];
        f.descriptor = sift.descriptors()[k];
        features.push_back(f);
      }
    }
  }
  return {HistogramPrestage::train(views).value(),
          DescriptorDatabase::build(features, extents).value()};
}

TwoStageConfig small_config() {
  TwoStageConfig config;
  config.max_width = kSize;
  config.max_height = kSize;
  config.candidates = 2;
  config.ratio = 0.8f;
  config.keypoints = 500;
  config.view_spacing_deg = 90;
  return config;
}

const std::array<std::array<float, 3>, 3> kColours{
    {{1.0f, 0.45f, 0.25f}, {0.3f, 1.0f, 0.4f}, {0.35f, 0.45f, 1.0f}}};

std::vector<Texture> coloured_classes() {
  return {make_texture(11, kColours[0]), make_texture(12, kColours[1]),
          make_texture(13, kColours[2])};
}

TEST(TwoStageClassifier, EveryDecisionHasItsOwnNameAndMessage) {
  lfr::testing::expect_complete_named_enum<TwoStageDecision>();
}

TEST(TwoStageClassifier, TurnedAndScaledViewsVerifyAsTheirClass) {
  const auto classes = coloured_classes();
  Trained trained = train(classes);
  const lfr::SteadyClock clock;
  auto classifier =
      TwoStageClassifier::create(small_config(), trained.prestage, trained.database, clock).value();
  for (std::uint16_t c = 0; c < std::uint16_t(classes.size()); ++c) {
    const auto rgb = render(classes[c], 20.0f, 0.85f);
    const auto r = classifier.classify(view_of(rgb));
    ASSERT_TRUE(r) << "class " << c;
    EXPECT_EQ(r->decision, TwoStageDecision::verified) << "class " << c;
    EXPECT_EQ(r->class_id, c);
    ASSERT_EQ(r->candidates.size(), 2u);
    EXPECT_EQ(r->candidates[0].class_id, c);  // the colours tell the classes apart
    ASSERT_FALSE(r->hypotheses.empty());
    EXPECT_EQ(r->hypotheses[0].class_id, c);
    EXPECT_GE(r->hypotheses[0].inliers, 10u);
    EXPECT_GT(r->keypoints, 0u);
    EXPECT_EQ(r->keypoints, classifier.query_keypoints().size());
    EXPECT_EQ(r->matches, classifier.matches().size());
    EXPECT_LT(r->yaw, 360);
    EXPECT_GE(r->ms.total, r->ms.sift);
  }
}

TEST(TwoStageClassifier, SiftDecidesAmongClassesOfOneColour) {
  // One colour for all: the pre-stage cannot rank them, the verification must.
  const std::vector<Texture> classes{make_texture(21, kColours[1]), make_texture(22, kColours[1]),
                                     make_texture(23, kColours[1])};
  Trained trained = train(classes);
  const lfr::SteadyClock clock;
  TwoStageConfig config = small_config();
  config.candidates = 3;
  auto classifier =
      TwoStageClassifier::create(config, trained.prestage, trained.database, clock).value();
  for (std::uint16_t c = 0; c < std::uint16_t(classes.size()); ++c) {
    const auto rgb = render(classes[c], -25.0f, 1.1f);
    const auto r = classifier.classify(view_of(rgb));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->decision, TwoStageDecision::verified) << "class " << c;
    EXPECT_EQ(r->class_id, c);
    EXPECT_EQ(r->candidates.size(), 3u);
  }
}

TEST(TwoStageClassifier, HistogramAndGreyGiveWhatTheRgbImageGives) {
  const auto classes = coloured_classes();
  Trained trained = train(classes);
  const lfr::SteadyClock clock;
  auto classifier =
      TwoStageClassifier::create(small_config(), trained.prestage, trained.database, clock).value();
  const auto rgb = render(classes[1], 10.0f, 0.9f);
  const auto from_rgb = classifier.classify(view_of(rgb)).value();
  const TwoStageDecision decision = from_rgb.decision;
  const std::uint16_t class_id = from_rgb.class_id;
  const std::uint16_t yaw = from_rgb.yaw;
  const std::size_t keypoints = from_rgb.keypoints;
  const std::size_t matches = from_rgb.matches;
  const auto grey = grey_of(rgb);
  const auto histogram = ColourHistogram::compute(rgb.data(), kSize, kSize, kRowBytes).value();
  const auto given = classifier.classify(histogram, grey_view(grey)).value();
  EXPECT_EQ(given.decision, decision);
  EXPECT_EQ(given.class_id, class_id);
  EXPECT_EQ(given.yaw, yaw);
  EXPECT_EQ(given.keypoints, keypoints);
  EXPECT_EQ(given.matches, matches);
  EXPECT_EQ(given.ms.histogram, 0.0);
}

TEST(TwoStageClassifier, YawWindowKeepsTheRightClass) {
  const auto classes = coloured_classes();
  Trained trained = train(classes);
  const lfr::SteadyClock clock;
  TwoStageConfig config = small_config();
  config.yaw_window_deg = 30;  // only the view nearest to the pre-stage's yaw is searched
  auto classifier =
      TwoStageClassifier::create(config, trained.prestage, trained.database, clock).value();
  const auto rgb = render(classes[2], 5.0f, 1.0f);
  const auto r = classifier.classify(view_of(rgb)).value();
  EXPECT_EQ(r.decision, TwoStageDecision::verified);
  EXPECT_EQ(r.class_id, 2);
  ASSERT_FALSE(r.hypotheses.empty());
  EXPECT_EQ(trained.database.view_yaw(r.hypotheses[0].view), r.candidates[0].yaw);
}

TEST(TwoStageClassifier, UntexturedViewFallsBackOnThePrestage) {
  const auto classes = coloured_classes();
  Trained trained = train(classes);
  const lfr::SteadyClock clock;
  auto classifier =
      TwoStageClassifier::create(small_config(), trained.prestage, trained.database, clock).value();
  // A plain disk in class 2's colour: no texture for SIFT, but the colour still points.
  const auto rgb = render(make_texture(99, kColours[2], true), 0.0f, 1.0f);
  const auto r = classifier.classify(view_of(rgb)).value();
  EXPECT_EQ(r.decision, TwoStageDecision::fallback);
  EXPECT_TRUE(r.hypotheses.empty());
  EXPECT_EQ(r.class_id, r.candidates[0].class_id);
  EXPECT_EQ(r.class_id, 2);
  EXPECT_EQ(r.yaw, r.candidates[0].yaw);
}

TEST(TwoStageClassifier, RefusesConfigurationsOutOfRange) {
  const auto classes = coloured_classes();
  Trained trained = train(classes);
  const lfr::SteadyClock clock;
  const auto refused = [&](auto change) {
    TwoStageConfig config = small_config();
    change(config);
    const auto c = TwoStageClassifier::create(config, trained.prestage, trained.database, clock);
    return !c && c.error() == Error::invalid_input;
  };
  EXPECT_TRUE(refused([](TwoStageConfig& c) { c.max_width = 0; }));
  EXPECT_TRUE(refused([](TwoStageConfig& c) { c.max_height = 0; }));
  EXPECT_TRUE(refused([](TwoStageConfig& c) { c.candidates = 0; }));
  EXPECT_TRUE(
      refused([](TwoStageConfig& c) { c.candidates = lfr::recog::kMaxFallbackCandidates + 1; }));
  EXPECT_TRUE(refused([](TwoStageConfig& c) { c.ratio = 0.0f; }));
  EXPECT_TRUE(refused([](TwoStageConfig& c) { c.ratio = 1.5f; }));
  EXPECT_TRUE(refused([](TwoStageConfig& c) { c.ratio = std::nanf(""); }));
  EXPECT_TRUE(refused([](TwoStageConfig& c) { c.keypoints = 0; }));
  EXPECT_TRUE(refused([](TwoStageConfig& c) { c.max_clusters = 0; }));
  EXPECT_TRUE(refused([](TwoStageConfig& c) { c.view_spacing_deg = 181; }));
  EXPECT_TRUE(refused([](TwoStageConfig& c) { c.sift.levels_per_octave = 0; }));
  EXPECT_TRUE(refused([](TwoStageConfig& c) { c.clusters.min_cluster = 2; }));
}

TEST(TwoStageClassifier, RefusesImagesOfTheWrongSize) {
  const auto classes = coloured_classes();
  Trained trained = train(classes);
  const lfr::SteadyClock clock;
  auto classifier =
      TwoStageClassifier::create(small_config(), trained.prestage, trained.database, clock).value();
  const auto rgb = render(classes[0], 0.0f, 1.0f);
  const auto grey = grey_of(rgb);
  const auto histogram = ColourHistogram::compute(rgb.data(), kSize, kSize, kRowBytes).value();
  const std::vector<std::uint8_t> big(std::size_t{kSize + 1} * (kSize + 1) * 3, 100);
  const std::vector<std::uint8_t> mask(std::size_t{kSize} * kSize, 1);
  const auto refused = [](const auto& r) { return !r && r.error() == Error::invalid_input; };

  EXPECT_TRUE(refused(classifier.classify(RgbView{})));
  EXPECT_TRUE(refused(classifier.classify(RgbView{rgb.data(), 0, kSize, kRowBytes})));
  EXPECT_TRUE(refused(classifier.classify(RgbView{rgb.data(), kSize, 0, kRowBytes})));
  EXPECT_TRUE(refused(
      classifier.classify(RgbView{big.data(), kSize + 1, kSize + 1, std::size_t{kSize + 1} * 3})));
  EXPECT_TRUE(refused(classifier.classify(RgbView{big.data(), kSize, kSize + 1, kRowBytes})));
  EXPECT_TRUE(refused(classifier.classify(RgbView{rgb.data(), kSize, kSize, kRowBytes - 1})));
  // A mask must have the image's size.
  EXPECT_TRUE(refused(classifier.classify(
      view_of(rgb), GreyView<std::uint8_t>{mask.data(), kSize - 1, kSize, kSize})));
  EXPECT_TRUE(refused(classifier.classify(
      view_of(rgb), GreyView<std::uint8_t>{mask.data(), kSize, kSize, kSize - 1})));

  EXPECT_TRUE(refused(classifier.classify(histogram, GreyView<std::uint8_t>{})));
  EXPECT_TRUE(refused(classifier.classify(
      histogram, GreyView<std::uint8_t>{big.data(), kSize + 1, kSize, kSize + 1})));
  EXPECT_TRUE(refused(
      classifier.classify(histogram, GreyView<std::uint8_t>{grey.data(), kSize, kSize, 1})));
  EXPECT_TRUE(refused(classifier.classify(
      histogram, grey_view(grey), GreyView<std::uint8_t>{mask.data(), kSize, kSize / 2, kSize})));

  // Smaller images are accepted, and so is a mask of the image's size.
  const auto half = classifier.classify(RgbView{rgb.data(), kSize / 2, kSize / 2, kRowBytes});
  EXPECT_TRUE(half);
  const auto masked = classifier.classify(view_of(rgb), grey_view(mask));
  ASSERT_TRUE(masked);
  EXPECT_EQ(masked->class_id, 0);
}

TEST(TwoStageClassifier, YawMovesTowardsTheNeighbouringViewByItsInliers) {
  // Two views of class 4, at yaw 0 and 90, and one of class 5 at yaw 90.
  std::vector<lfr::recog::TrainingFeature> features(3);
  features[0] = {4, 0, 0, {10.0f, 10.0f, 2.0f, 0.0f, 0.02f, 0, 1}, {}, {}, false};
  features[1] = {4, 1, 90, {10.0f, 10.0f, 2.0f, 0.0f, 0.02f, 0, 1}, {}, {}, false};
  features[2] = {5, 0, 90, {10.0f, 10.0f, 2.0f, 0.0f, 0.02f, 0, 1}, {}, {}, false};
  const auto db = DescriptorDatabase::build(features).value();
  std::array<PoseHypothesis, 3> found{};
  found[0].class_id = 4;
  found[0].view = 0;
  found[0].inliers = 30;
  found[1].class_id = 5;
  found[1].view = 2;
  found[1].inliers = 20;
  found[2].class_id = 4;
  found[2].view = 1;
  found[2].inliers = 10;
  EXPECT_EQ(lfr::recog::estimated_yaw(found, db, 90), 23);  // 0 + 90 * 10 / 40, rounded
  EXPECT_EQ(lfr::recog::estimated_yaw(found, db, 0), 0);
  EXPECT_EQ(lfr::recog::estimated_yaw(found, db, 45), 0);  // no neighbour 45 degrees away
  EXPECT_EQ(lfr::recog::estimated_yaw(std::span(found).first(1), db, 90), 0);
}

}  // namespace
}  // namespace two_stage_classifier_test
