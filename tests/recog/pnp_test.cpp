#include "lfr/recog/pose/pnp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "pnp_scenes.hpp"
#include "pose/p3p.hpp"

namespace pnp_test {
namespace {

using lfr::lf::Pose;
using lfr::recog::Error;
using lfr::recog::PnpOptions;
using lfr::recog::PnpRansac;
using lfr::testing::pnp::make_scene;
using lfr::testing::pnp::rotation_error_deg;
using lfr::testing::pnp::Scene;
using lfr::testing::pnp::SceneSpec;
using lfr::testing::pnp::translation_error_m;
using lfr::testing::pnp::vga_camera;

constexpr int kScenes = 25;

PnpRansac solver(std::size_t capacity = 256, const PnpOptions& options = {}) {
  return PnpRansac::create(capacity, options).value();
}

// Solves `kScenes` scenes of `spec`, expecting each pose within the bounds and, for every
// scene, >= 95 % of its true inliers marked and no outlier.
void expect_accurate(const SceneSpec& spec, double max_rotation_deg, double max_translation_m,
                     std::uint32_t seed, const PnpOptions& options = {}) {
  std::mt19937 rng(seed);
  PnpRansac pnp = solver(256, options);
  for (int i = 0; i < kScenes; ++i) {
    const Scene s = make_scene(rng, spec);
    const auto result = pnp.solve(s.object, s.image, vga_camera());
    ASSERT_TRUE(result) << "scene " << i << ": " << name(result.error());
    EXPECT_LT(rotation_error_deg(result->pose.rotation, s.truth.rotation), max_rotation_deg)
        << "scene " << i;
    EXPECT_LT(translation_error_m(result->pose.translation, s.truth.translation), max_translation_m)
        << "scene " << i;
    const auto mask = pnp.inliers();
    ASSERT_EQ(mask.size(), s.object.size());
    std::size_t true_inliers = 0;
    std::size_t found = 0;
    std::size_t false_inliers = 0;
    for (std::size_t j = 0; j < mask.size(); ++j) {
      true_inliers += s.inlier[j];
      found += (s.inlier[j] != 0 && mask[j] != 0) ? 1 : 0;
      false_inliers += (s.inlier[j] == 0 && mask[j] != 0) ? 1 : 0;
    }
    EXPECT_GE(static_cast<double>(found), 0.95 * static_cast<double>(true_inliers))
        << "scene " << i;
    EXPECT_EQ(false_inliers, 0u) << "scene " << i;
    EXPECT_EQ(result->inliers, found + false_inliers);
  }
}

TEST(PnpRansac, RecoversAKnownPoseFromExactCorrespondences) {
  expect_accurate({.points = 20}, 0.01, 1e-5, 1);
}

TEST(PnpRansac, RecoversAPoseFromJustFourExactCorrespondences) {
  PnpOptions options;
  options.min_inliers = 4;
  expect_accurate({.points = 4}, 0.01, 1e-5, 2, options);
}

TEST(PnpRansac, StaysWithinHalfADegreeUnderHalfAPixelOfNoise) {
  expect_accurate({.points = 50, .noise_px = 0.5f}, 0.5, 0.01, 3);
}

TEST(PnpRansac, FindsThePoseAndTheInliersAmongThirtyPercentOutliers) {
  expect_accurate({.points = 100, .outlier_ratio = 0.3, .noise_px = 0.5f}, 0.5, 0.01, 4);
}

TEST(PnpRansac, FindsThePoseAndTheInliersAmongSixtyPercentOutliers) {
  expect_accurate({.points = 100, .outlier_ratio = 0.6, .noise_px = 0.5f}, 0.5, 0.01, 5);
}

TEST(PnpRansac, ExactDataWithOutliersGivesAnExactPose) {
  expect_accurate({.points = 60, .outlier_ratio = 0.5}, 0.01, 1e-5, 6);
}

TEST(PnpRansac, HandlesCoplanarPoints) {
  expect_accurate({.points = 20, .coplanar = true}, 0.01, 1e-5, 7);
  // A disc seen nearly face-on from up to a metre pins its tilt down less well than a ball:
  // at 0.5 px the least-squares pose (whose residual is below the truth's in every scene
  // here) is up to about 2.5 degrees off, so the bound is wider than for a ball.
  expect_accurate({.points = 60, .outlier_ratio = 0.3, .noise_px = 0.5f, .coplanar = true}, 4.0,
                  0.03, 8);
}

TEST(PnpRansac, ReportsTheIterationsItNeededAndTheResidual) {
  std::mt19937 rng(9);
  PnpRansac pnp = solver();
  const Scene s = make_scene(rng, {.points = 100, .outlier_ratio = 0.3, .noise_px = 0.5f});
  const auto result = pnp.solve(s.object, s.image, vga_camera());
  ASSERT_TRUE(result);
  // At 70 % inliers the adaptive count is about 50 samples, far below the cap.
  EXPECT_GT(result->iterations, 0u);
  EXPECT_LT(result->iterations, 200u);
  EXPECT_GT(result->rms_px, 0.3f);
  EXPECT_LT(result->rms_px, 1.0f);
}

TEST(PnpRansac, ReportsCollinearPointsAsNoMatch) {
  const Pose truth{glm::mat3(1.0f), {0.01f, -0.02f, 0.5f}};
  std::vector<glm::vec3> object;
  std::vector<glm::vec2> image;
  for (int i = 0; i < 20; ++i) {
    const glm::vec3 x = glm::vec3(-0.1f, 0.05f, 0.02f) +
                        0.01f * static_cast<float>(i) * glm::vec3(1.0f, -0.5f, 0.3f);
    object.push_back(x);
    image.push_back(lfr::testing::pnp::project(truth, x, vga_camera()));
  }
  PnpRansac pnp = solver();
  const auto result = pnp.solve(object, image, vga_camera());
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error(), Error::no_match);
  EXPECT_TRUE(pnp.inliers().empty());
}

TEST(PnpRansac, ReportsCoincidentPointsAsNoMatch) {
  const std::vector<glm::vec3> object(10, glm::vec3(0.01f, 0.02f, 0.5f));
  const std::vector<glm::vec2> image(10, glm::vec2(330.0f, 260.0f));
  PnpRansac pnp = solver();
  const auto result = pnp.solve(object, image, vga_camera());
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error(), Error::no_match);
}

TEST(PnpRansac, ReportsPureNoiseAsNoMatch) {
  std::mt19937 rng(10);
  Scene s = make_scene(rng, {.points = 40, .outlier_ratio = 1.0});
  PnpOptions options;
  options.min_inliers = 12;
  PnpRansac pnp = solver(64, options);
  const auto result = pnp.solve(s.object, s.image, vga_camera());
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error(), Error::no_match);
}

TEST(PnpRansac, RefusesFewerThanFourCorrespondences) {
  std::mt19937 rng(11);
  const Scene s = make_scene(rng, {.points = 3});
  PnpRansac pnp = solver();
  const auto result = pnp.solve(s.object, s.image, vga_camera());
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error(), Error::invalid_input);
}

TEST(PnpRansac, RefusesSpansOfDifferentSizes) {
  std::mt19937 rng(12);
  const Scene s = make_scene(rng, {.points = 20});
  PnpRansac pnp = solver();
  const auto result =
      pnp.solve(s.object, std::span<const glm::vec2>(s.image).first(19), vga_camera());
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error(), Error::invalid_input);
}

TEST(PnpRansac, RefusesValuesThatAreNotFinite) {
  std::mt19937 rng(13);
  const Scene s = make_scene(rng, {.points = 20});
  PnpRansac pnp = solver();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Scene bad_object = s;
  bad_object.object[7].y = nan;
  EXPECT_EQ(pnp.solve(bad_object.object, s.image, vga_camera()).error(), Error::invalid_input);
  Scene bad_image = s;
  bad_image.image[19].x = std::numeric_limits<float>::infinity();
  EXPECT_EQ(pnp.solve(s.object, bad_image.image, vga_camera()).error(), Error::invalid_input);
  auto k = vga_camera();
  k.cx = nan;
  EXPECT_EQ(pnp.solve(s.object, s.image, k).error(), Error::invalid_input);
  k = vga_camera();
  k.fy = 0.0f;
  EXPECT_EQ(pnp.solve(s.object, s.image, k).error(), Error::invalid_input);
  EXPECT_TRUE(pnp.solve(s.object, s.image, vga_camera()));
}

TEST(PnpRansac, RefusesMoreCorrespondencesThanItsCapacity) {
  std::mt19937 rng(14);
  const Scene s = make_scene(rng, {.points = 33});
  PnpRansac pnp = solver(32);
  const auto result = pnp.solve(s.object, s.image, vga_camera());
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error(), Error::capacity_exceeded);
  EXPECT_TRUE(pnp.solve(std::span<const glm::vec3>(s.object).first(32),
                        std::span<const glm::vec2>(s.image).first(32), vga_camera()));
}

TEST(PnpRansac, CreateRefusesNonsenseOptions) {
  EXPECT_FALSE(PnpRansac::create(0));
  EXPECT_FALSE(PnpRansac::create(std::size_t{1} << 25));
  const auto refused = [](auto change) {
    PnpOptions o;
    change(o);
    return !PnpRansac::create(16, o);
  };
  EXPECT_TRUE(refused([](PnpOptions& o) { o.inlier_px = 0.0f; }));
  EXPECT_TRUE(refused([](PnpOptions& o) { o.inlier_px = std::numeric_limits<float>::infinity(); }));
  EXPECT_TRUE(refused([](PnpOptions& o) { o.confidence = 1.0f; }));
  EXPECT_TRUE(refused([](PnpOptions& o) { o.confidence = 0.0f; }));
  EXPECT_TRUE(refused([](PnpOptions& o) { o.max_iterations = 0; }));
  EXPECT_TRUE(refused([](PnpOptions& o) { o.min_inliers = 3; }));
  EXPECT_FALSE(refused([](PnpOptions& o) { o.refine_iterations = 0; }));
}

TEST(PnpRansac, GivesBitIdenticalResultsForTheSameSeed) {
  std::mt19937 rng(15);
  const Scene s = make_scene(rng, {.points = 80, .outlier_ratio = 0.5, .noise_px = 1.0f});
  PnpOptions options;
  options.seed = 42;
  PnpRansac a = solver(128, options);
  PnpRansac b = solver(128, options);
  const auto ra = a.solve(s.object, s.image, vga_camera());
  const auto rb = b.solve(s.object, s.image, vga_camera());
  const auto again = a.solve(s.object, s.image, vga_camera());
  ASSERT_TRUE(ra && rb && again);
  for (const auto* r : {&*rb, &*again}) {
    EXPECT_EQ(std::memcmp(&ra->pose, &r->pose, sizeof(Pose)), 0);
    EXPECT_EQ(ra->inliers, r->inliers);
    EXPECT_EQ(ra->iterations, r->iterations);
    EXPECT_EQ(std::memcmp(&ra->rms_px, &r->rms_px, sizeof(float)), 0);
  }
  const auto ma = a.inliers();
  const auto mb = b.inliers();
  ASSERT_EQ(ma.size(), mb.size());
  EXPECT_TRUE(std::equal(ma.begin(), ma.end(), mb.begin()));
}

TEST(PnpRansac, WithoutRefinementStillFindsThePose) {
  PnpOptions options;
  options.refine_iterations = 0;
  std::mt19937 rng(16);
  PnpRansac pnp = solver(128, options);
  const Scene s = make_scene(rng, {.points = 50, .outlier_ratio = 0.3});
  const auto result = pnp.solve(s.object, s.image, vga_camera());
  ASSERT_TRUE(result);
  EXPECT_LT(rotation_error_deg(result->pose.rotation, s.truth.rotation), 0.01);
}

TEST(RefinePose, ConvergesToTheTruthFromAPerturbedPose) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < kScenes; ++i) {
    const Scene s = make_scene(rng, {.points = 30});
    // 5 degrees about a random axis, 2 cm in a random direction.
    const glm::vec3 axis = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
    const glm::vec3 shift = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
    const Pose turn = Pose::from_axis_angle(axis * (5.0f * 3.14159265f / 180.0f), {});
    Pose start{turn.rotation * s.truth.rotation, s.truth.translation + 0.02f * shift};
    ASSERT_NEAR(rotation_error_deg(start.rotation, s.truth.rotation), 5.0, 1e-3);
    const Pose refined = lfr::recog::refine_pose(start, s.object, s.image, vga_camera(), 10);
    EXPECT_LT(rotation_error_deg(refined.rotation, s.truth.rotation), 0.01) << "scene " << i;
    EXPECT_LT(translation_error_m(refined.translation, s.truth.translation), 1e-5) << "scene " << i;
  }
}

TEST(RefinePose, LeavesThePoseAloneWithTooFewPointsOrBadIntrinsics) {
  std::mt19937 rng(18);
  const Scene s = make_scene(rng, {.points = 10});
  const Pose start{glm::mat3(1.0f), {0.0f, 0.0f, 0.5f}};
  const auto two_object = std::span<const glm::vec3>(s.object).first(2);
  const auto two_image = std::span<const glm::vec2>(s.image).first(2);
  const Pose a = lfr::recog::refine_pose(start, two_object, two_image, vga_camera(), 10);
  EXPECT_EQ(std::memcmp(&a, &start, sizeof(Pose)), 0);
  const Pose b = lfr::recog::refine_pose(start, s.object, s.image, lfr::lf::Intrinsics{}, 10);
  EXPECT_EQ(std::memcmp(&b, &start, sizeof(Pose)), 0);
}

TEST(P3p, OneOfItsSolutionsIsTheTruthOnThreeExactPoints) {
  std::mt19937 rng(19);
  for (int i = 0; i < 200; ++i) {
    const Scene s = make_scene(rng, {.points = 3});
    std::array<glm::dvec3, 3> model{};
    std::array<glm::dvec3, 3> bearings{};
    for (std::size_t j = 0; j < 3; ++j) {
      model[j] = glm::dvec3(s.object[j]);
      bearings[j] =
          glm::normalize(glm::dvec3(s.truth.rotation * s.object[j] + s.truth.translation));
    }
    std::array<lfr::recog::p3p::Solution, 4> solutions{};
    const int count = lfr::recog::p3p::solve(model, bearings, solutions);
    ASSERT_GE(count, 1) << "triangle " << i;
    double best_rotation = 1e9;
    double best_translation = 1e9;
    for (int j = 0; j < count; ++j) {
      const auto& sol = solutions[static_cast<std::size_t>(j)];
      const double r = rotation_error_deg(glm::mat3(sol.rotation), s.truth.rotation);
      if (r < best_rotation) {
        best_rotation = r;
        best_translation = translation_error_m(glm::vec3(sol.translation), s.truth.translation);
      }
    }
    EXPECT_LT(best_rotation, 0.01) << "triangle " << i;
    EXPECT_LT(best_translation, 1e-5) << "triangle " << i;
  }
}

TEST(P3p, FindsNothingForACollinearTriangle) {
  const std::array<glm::dvec3, 3> model{glm::dvec3(0.0), glm::dvec3(0.1, 0.0, 0.0),
                                        glm::dvec3(0.2, 0.0, 0.0)};
  const std::array<glm::dvec3, 3> bearings{glm::normalize(glm::dvec3(-0.1, 0.0, 1.0)),
                                           glm::normalize(glm::dvec3(0.0, 0.0, 1.0)),
                                           glm::normalize(glm::dvec3(0.1, 0.1, 1.0))};
  std::array<lfr::recog::p3p::Solution, 4> solutions{};
  EXPECT_EQ(lfr::recog::p3p::solve(model, bearings, solutions), 0);
}

TEST(P3p, RealRootsOfAQuarticAreFoundInOrder) {
  // (x + 3)(x - 0.5)(x - 1)(x - 2) = x^4 - 0.5 x^3 - 7 x^2 + 9.5 x - 3
  std::array<double, 4> roots{};
  ASSERT_EQ(lfr::recog::p3p::real_roots({-3.0, 9.5, -7.0, -0.5, 1.0}, roots), 4);
  EXPECT_NEAR(roots[0], -3.0, 1e-12);
  EXPECT_NEAR(roots[1], 0.5, 1e-12);
  EXPECT_NEAR(roots[2], 1.0, 1e-12);
  EXPECT_NEAR(roots[3], 2.0, 1e-12);
  // (x^2 + 1)(x - 4) has one real root; a negligible x^4 term leaves it a cubic.
  ASSERT_EQ(lfr::recog::p3p::real_roots({-4.0, 1.0, -4.0, 1.0, 1e-20}, roots), 1);
  EXPECT_NEAR(roots[0], 4.0, 1e-12);
  EXPECT_EQ(lfr::recog::p3p::real_roots({1.0, 0.0, 1.0, 0.0, 1.0}, roots), 0);
}

}  // namespace
}  // namespace pnp_test
