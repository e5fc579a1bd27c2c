// Descriptor matching and pose verification allocate nothing per frame (runtime rule: no
// heap after start).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "lfr/recog/match/descriptor_database.hpp"
#include "lfr/recog/match/pose_clusters.hpp"
#include "lfr/testing/allocation_guard.hpp"

namespace {

using lfr::recog::Descriptor;
using lfr::recog::Keypoint;

TEST(MatchingRealTime, FramesAllocateNothing) {
  // init: 10 classes x 4 views x 100 random features in 160 x 160 training views.
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<lfr::recog::TrainingFeature> features;
  std::vector<lfr::recog::ViewExtent> extents;
  for (std::uint16_t c = 0; c < 10; ++c) {
    for (std::uint16_t v = 0; v < 4; ++v) {
      extents.push_back({c, v, 160.0f, 160.0f});
      for (int k = 0; k < 100; ++k) {
        lfr::recog::TrainingFeature f;
        f.class_id = c;
        f.view_id = v;
        f.yaw = std::uint16_t(90 * v);
        f.keypoint = {150.0f * unit(rng) + 5.0f,
                      150.0f * unit(rng) + 5.0f,
                      1.6f + 6.0f * unit(rng),
                      6.28f * unit(rng),
                      0.02f,
                      0,
                      1};
        for (auto& b : f.descriptor) {
          b = std::uint8_t(byte(rng));
        }
        features.push_back(f);
      }
    }
  }
  auto db = lfr::recog::DescriptorDatabase::build(features, extents).value();
  // The query: class 3's view 1 turned by 30 degrees, halved and moved, with noisy
  // descriptors, and 100 unrelated keypoints.
  std::vector<Descriptor> query;
  std::vector<Keypoint> keypoints;
  const float c = 0.5f * std::cos(0.5236f);
  const float s = 0.5f * std::sin(0.5236f);
  for (const auto& f : features) {
    if (f.class_id != 3 || f.view_id != 1) {
      continue;
    }
    Descriptor d = f.descriptor;
    for (auto& b : d) {
      b = std::uint8_t(std::clamp(int(b) + byte(rng) / 32 - 4, 0, 255));
    }
    query.push_back(d);
    const Keypoint& k = f.keypoint;
    keypoints.push_back({c * k.x - s * k.y + 60.0f, s * k.x + c * k.y + 40.0f, 0.5f * k.sigma,
                         std::fmod(k.orientation + 0.5236f, 6.2832f), 0.02f, 0, 1});
  }
  for (int i = 0; i < 100; ++i) {
    Descriptor d;
    for (auto& b : d) {
      b = std::uint8_t(byte(rng));
    }
    query.push_back(d);
    keypoints.push_back({200.0f * unit(rng), 200.0f * unit(rng), 2.0f, 1.0f, 0.02f, 0, 1});
  }
  auto verifier = lfr::recog::PoseClusters::create({}, {512, 32}).value();
  std::vector<lfr::recog::Match> matches(512);
  std::vector<lfr::recog::PoseHypothesis> hypotheses(4);
  const std::vector<std::uint16_t> candidates{3, 5, 7};
  const std::vector<lfr::recog::ClassWindow> windows{{3, 80, 30}, {5, 0, 360}};
  // start
  lfr::testing::AllocationGuard guard;
  int right = 0;
  for (int frame = 0; frame < 100; ++frame) {
    const std::size_t n = frame % 2 == 0 ? db.match(query, candidates, 0.8f, matches)
                                         : db.match_within(query, windows, 0.8f, matches);
    const auto found = verifier.verify(keypoints, {matches.data(), n}, db, hypotheses);
    ASSERT_TRUE(found);
    right += (found.value() >= 1 && hypotheses[0].class_id == 3 && hypotheses[0].view_id == 1 &&
              hypotheses[0].inliers >= 90)
                 ? 1
                 : 0;
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(right, 100);
}

}  // namespace
