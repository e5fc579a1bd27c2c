#include "lfr/recog/match/pose_clusters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <vector>

namespace {

using lfr::recog::Affine;
using lfr::recog::DescriptorDatabase;
using lfr::recog::Keypoint;
using lfr::recog::Match;
using lfr::recog::PoseClusterCapacity;
using lfr::recog::PoseClusterOptions;
using lfr::recog::PoseClusters;
using lfr::recog::PoseHypothesis;
using lfr::recog::TrainingFeature;
using lfr::recog::ViewExtent;

constexpr float kPi = std::numbers::pi_v<float>;
constexpr int kPerView = 60;
constexpr float kViewW = 200.0f;
constexpr float kViewH = 150.0f;

// 3 classes x 4 views, kPerView random keypoints each, in 200 x 150 training images.
struct Scene {
  DescriptorDatabase db;
  std::vector<Keypoint> query;
  std::vector<Match> matches;
  std::set<std::uint32_t> true_matches;  // indices into matches
};

DescriptorDatabase make_database(std::mt19937& rng) {
  std::uniform_real_distribution<float> x(5.0f, kViewW - 5.0f);
  std::uniform_real_distribution<float> y(5.0f, kViewH - 5.0f);
  std::uniform_real_distribution<float> sigma(1.6f, 8.0f);
  std::uniform_real_distribution<float> angle(0.0f, 2.0f * kPi);
  std::vector<TrainingFeature> f;
  std::vector<ViewExtent> extents;
  for (std::uint16_t c = 0; c < 3; ++c) {
    for (std::uint16_t v = 0; v < 4; ++v) {
      extents.push_back({c, v, kViewW, kViewH});
      for (int k = 0; k < kPerView; ++k) {
        TrainingFeature t;
        t.class_id = c;
        t.view_id = v;
        t.yaw = std::uint16_t(90 * v);
        t.keypoint = {x(rng), y(rng), sigma(rng), angle(rng), 0.02f, 0, 1};
        f.push_back(t);
      }
    }
  }
  return DescriptorDatabase::build(f, extents).value();
}

float wrap(float a) {
  a = std::fmod(a, 2.0f * kPi);
  return a < 0 ? a + 2.0f * kPi : a;
}

// The keypoints of the database's view `view` seen through `a` (with a little noise), matched
// to their entries; keypoint scale and orientation follow the local linear map.
void add_object(Scene& s, std::uint32_t view, const Affine& a, std::mt19937& rng) {
  std::normal_distribution<float> noise(0.0f, 0.3f);
  const float det = a[0] * a[4] - a[1] * a[3];
  for (std::size_t e = 0; e < s.db.size(); ++e) {
    if (s.db.view_of(e) != view) {
      continue;
    }
    const Keypoint k = s.db.keypoint(e);
    Keypoint q;
    q.x = a[0] * k.x + a[1] * k.y + a[2] + noise(rng);
    q.y = a[3] * k.x + a[4] * k.y + a[5] + noise(rng);
    q.sigma = k.sigma * std::sqrt(det);
    const float dx = std::cos(k.orientation);
    const float dy = std::sin(k.orientation);
    q.orientation = wrap(std::atan2(a[3] * dx + a[4] * dy, a[0] * dx + a[1] * dy));
    s.true_matches.insert(std::uint32_t(s.matches.size()));
    s.matches.push_back({std::uint32_t(s.query.size()), std::uint32_t(e), 100, 400});
    s.query.push_back(q);
  }
}

// Query keypoints anywhere in a 640 x 480 image matched to random entries.
void add_random(Scene& s, int count, std::mt19937& rng) {
  std::uniform_real_distribution<float> x(0.0f, 640.0f);
  std::uniform_real_distribution<float> y(0.0f, 480.0f);
  std::uniform_real_distribution<float> sigma(1.6f, 12.0f);
  std::uniform_real_distribution<float> angle(0.0f, 2.0f * kPi);
  std::uniform_int_distribution<std::uint32_t> entry(0, std::uint32_t(s.db.size() - 1));
  for (int i = 0; i < count; ++i) {
    s.matches.push_back({std::uint32_t(s.query.size()), entry(rng), 300, 400});
    s.query.push_back({x(rng), y(rng), sigma(rng), angle(rng), 0.02f, 0, 1});
  }
}

void shuffle(Scene& s, std::mt19937& rng) {
  std::vector<std::uint32_t> order(s.matches.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) {
    order[i] = i;
  }
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<Match> m(order.size());
  std::set<std::uint32_t> t;
  for (std::uint32_t i = 0; i < order.size(); ++i) {
    m[i] = s.matches[order[i]];
    if (s.true_matches.count(order[i]) != 0) {
      t.insert(i);
    }
  }
  s.matches = m;
  s.true_matches = t;
}

Affine similarity(float scale, float degrees, float tx, float ty) {
  const float c = scale * std::cos(degrees * kPi / 180.0f);
  const float s = scale * std::sin(degrees * kPi / 180.0f);
  return {c, -s, tx, s, c, ty};
}

// Largest distance between where the two transforms put the training view's corners.
float corner_error(const Affine& a, const Affine& b) {
  float worst = 0.0f;
  for (const float x : {0.0f, kViewW}) {
    for (const float y : {0.0f, kViewH}) {
      worst =
          std::max(worst, std::hypot(a[0] * x + a[1] * y + a[2] - (b[0] * x + b[1] * y + b[2]),
                                     a[3] * x + a[4] * y + a[5] - (b[3] * x + b[4] * y + b[5])));
    }
  }
  return worst;
}

std::uint32_t view_index(const DescriptorDatabase& db, std::uint16_t c, std::uint16_t v) {
  for (std::uint32_t i = 0; i < db.views(); ++i) {
    if (db.view_class(i) == c && db.view_id(i) == v) {
      return i;
    }
  }
  return ~0u;
}

class PoseClustersRecovery : public ::testing::TestWithParam<int> {};

TEST_P(PoseClustersRecovery, FindsTheViewAndTransformAmongHalfOutliers) {
  const int seed = GetParam();
  std::mt19937 rng(std::uint32_t(100 + seed));
  Scene s{make_database(rng), {}, {}, {}};
  // Similarities for even seeds, a sheared affine (out-of-plane rotation) for odd ones.
  const Affine truth = seed % 2 == 0
                           ? similarity(0.5f + 0.25f * float(seed), 40.0f * float(seed), 180, 120)
                           : Affine{0.85f, 0.25f, 260, -0.15f, 0.7f, 140};
  add_object(s, view_index(s.db, 1, 2), truth, rng);
  // 40 % to 60 % outliers.
  add_random(s, kPerView * (4 + seed % 3) / (6 - seed % 3), rng);
  shuffle(s, rng);
  auto verifier = PoseClusters::create().value();
  std::vector<PoseHypothesis> out(8);
  const std::size_t n = verifier.verify(s.query, s.matches, s.db, out).value();
  ASSERT_GE(n, 1u);
  const PoseHypothesis& h = out[0];
  EXPECT_EQ(h.class_id, 1);
  EXPECT_EQ(h.view_id, 2);
  EXPECT_LT(corner_error(h.affine, truth), 1.5f);
  EXPECT_GE(h.inliers, std::uint32_t(kPerView * 9 / 10));
  std::size_t right = 0;
  for (const std::uint32_t i : verifier.inliers(h)) {
    right += s.true_matches.count(i);
  }
  EXPECT_EQ(right, h.inliers) << "every inlier is a true match";
  EXPECT_LT(h.rms_residual, 1.0f);
  EXPECT_GT(h.score, 0.4f * float(h.inliers));
  for (std::size_t k = 1; k < n; ++k) {
    EXPECT_LT(out[k].inliers, 6u) << "anything else is small";
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, PoseClustersRecovery, ::testing::Range(0, 6));

TEST(PoseClusters, RandomMatchesGiveNoHypothesis) {
  std::size_t total = 0;
  for (int seed = 0; seed < 10; ++seed) {
    std::mt19937 rng(std::uint32_t(200 + seed));
    Scene s{make_database(rng), {}, {}, {}};
    add_random(s, 150, rng);
    auto verifier = PoseClusters::create().value();
    std::vector<PoseHypothesis> out(8);
    total += verifier.verify(s.query, s.matches, s.db, out).value();
  }
  EXPECT_EQ(total, 0u);
}

TEST(PoseClusters, TwoObjectsGiveTwoHypotheses) {
  std::mt19937 rng(300);
  Scene s{make_database(rng), {}, {}, {}};
  const Affine a = similarity(0.8f, -20.0f, 40, 60);
  const Affine b = similarity(1.2f, 75.0f, 520, 200);
  add_object(s, view_index(s.db, 0, 1), a, rng);
  add_object(s, view_index(s.db, 2, 3), b, rng);
  add_random(s, 80, rng);
  shuffle(s, rng);
  auto verifier = PoseClusters::create().value();
  std::vector<PoseHypothesis> out(8);
  const std::size_t n = verifier.verify(s.query, s.matches, s.db, out).value();
  ASSERT_GE(n, 2u);
  const PoseHypothesis* first = out[0].class_id == 0 ? &out[0] : &out[1];
  const PoseHypothesis* second = out[0].class_id == 0 ? &out[1] : &out[0];
  EXPECT_EQ(first->class_id, 0);
  EXPECT_EQ(first->view_id, 1);
  EXPECT_EQ(second->class_id, 2);
  EXPECT_EQ(second->view_id, 3);
  EXPECT_LT(corner_error(first->affine, a), 1.5f);
  EXPECT_LT(corner_error(second->affine, b), 1.5f);
  EXPECT_GE(first->inliers, 54u);
  EXPECT_GE(second->inliers, 54u);
  // Inliers are claimed once.
  std::set<std::uint32_t> seen;
  for (std::size_t k = 0; k < n; ++k) {
    for (const std::uint32_t i : verifier.inliers(out[k])) {
      EXPECT_TRUE(seen.insert(i).second) << i;
    }
  }
  // A single slot keeps the larger one.
  std::vector<PoseHypothesis> one(1);
  ASSERT_EQ(verifier.verify(s.query, s.matches, s.db, one).value(), 1u);
}

TEST(PoseClusters, SimilarityOfTheAffineGivesScaleAndRotation) {
  const auto s = lfr::recog::nearest_similarity(similarity(1.7f, 130.0f, 5, -3));
  EXPECT_NEAR(s.scale, 1.7f, 1e-5f);
  EXPECT_NEAR(s.angle, 130.0f * kPi / 180.0f, 1e-5f);
  EXPECT_EQ(s.tx, 5.0f);
  EXPECT_EQ(s.ty, -3.0f);
  PoseHypothesis h;
  h.affine = similarity(0.5f, -60.0f, 0, 0);
  EXPECT_NEAR(h.similarity().angle, -60.0f * kPi / 180.0f, 1e-5f);
  EXPECT_NEAR(h.similarity().scale, 0.5f, 1e-6f);
}

TEST(PoseClusters, RejectsBadInputAndCapacity) {
  EXPECT_FALSE(PoseClusters::create({}, {0, 4}));
  PoseClusterOptions two;
  two.min_inliers = 2;
  EXPECT_FALSE(PoseClusters::create(two));
  std::mt19937 rng(400);
  Scene s{make_database(rng), {}, {}, {}};
  add_random(s, 20, rng);
  auto small = PoseClusters::create({}, PoseClusterCapacity{10, 4}).value();
  std::vector<PoseHypothesis> out(2);
  EXPECT_EQ(small.verify(s.query, s.matches, s.db, out).error(),
            lfr::recog::Error::capacity_exceeded);
  auto verifier = PoseClusters::create().value();
  s.matches[3].query = 1000;
  EXPECT_EQ(verifier.verify(s.query, s.matches, s.db, out).error(),
            lfr::recog::Error::invalid_input);
  s.matches[3].query = 0;
  s.matches[4].entry = std::uint32_t(s.db.size());
  EXPECT_EQ(verifier.verify(s.query, s.matches, s.db, out).error(),
            lfr::recog::Error::invalid_input);
  EXPECT_EQ(verifier.verify(s.query, {}, s.db, out).value(), 0u);
}

}  // namespace
