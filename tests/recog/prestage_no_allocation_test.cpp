// The pre-stage allocates nothing per frame (runtime rule: no heap after start).
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "lfr/recog/prestage/colour_feature.hpp"
#include "lfr/recog/prestage/histogram_prestage.hpp"
#include "lfr/recog/prestage/paper_forest.hpp"
#include "lfr/recog/sift/octave_pyramid.hpp"
#include "lfr/testing/allocation_guard.hpp"

namespace {

std::vector<std::uint8_t> frame(int seed) {
  std::vector<std::uint8_t> img(128 * 128 * 3);
  for (std::size_t i = 0; i < img.size(); ++i) {
    img[i] = std::uint8_t((i * 7 + std::size_t(seed) * 13) % 251);
  }
  return img;
}

TEST(PrestageRealTime, FramesAllocateNothing) {
  // init
  auto pyramid = lfr::recog::OctavePyramid::create(128, 128, 4, 3).value();
  std::vector<lfr::recog::TrainingView> views;
  std::vector<glm::vec3> features;
  std::vector<std::uint16_t> classes;
  for (int c = 0; c < 20; ++c) {
    const auto img = frame(c);
    views.push_back({lfr::recog::ColourHistogram::compute(img.data(), 128, 128, 384).value(),
                     std::uint16_t(c), std::uint16_t(5 * c)});
    ASSERT_TRUE(pyramid.build_rgb8(img.data(), 128, 128, 384));
    features.push_back(lfr::recog::mean_rgb(pyramid.level(3)));
    classes.push_back(std::uint16_t(c));
  }
  auto model = lfr::recog::HistogramPrestage::train(views).value();
  const auto forest =
      lfr::recog::PaperForest::create({lfr::recog::PaperTree::train(features, classes).value()})
          .value();
  const auto img = frame(3);
  std::array<lfr::recog::Candidate, 10> top{};
  // start
  lfr::testing::AllocationGuard guard;
  int right = 0;
  for (int f = 0; f < 100; ++f) {
    ASSERT_TRUE(pyramid.build_rgb8(img.data(), 128, 128, 384));
    const auto paper = forest.classify(lfr::recog::mean_rgb(pyramid.level(3)));
    const auto h = lfr::recog::ColourHistogram::compute(img.data(), 128, 128, 384).value();
    ASSERT_EQ(model.classify(h, top), 10u);
    right += (paper.class_id == 3 && top[0].class_id == 3) ? 1 : 0;
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(right, 100);
}

}  // namespace
