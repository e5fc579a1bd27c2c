#include "lfr/lf/geometry/parabolic_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "lfr/lf/geometry/camera_frame.hpp"

namespace {

using lfr::lf::ParabolicMap;
constexpr float kPi = std::numbers::pi_v<float>;

class ParabolicCone : public ::testing::TestWithParam<float> {};

TEST_P(ParabolicCone, DirectionToUvAndBackRoundTrips) {
  const ParabolicMap map(GetParam());
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 10000; ++i) {
    // Uniform over the covered cone.
    const float cos_theta = 1.0f - u(rng) * (1.0f - std::cos(map.max_angle()));
    const float sin_theta = std::sqrt(1.0f - cos_theta * cos_theta);
    const float phi = 2.0f * kPi * u(rng);
    const glm::vec3 d(sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta);
    ASSERT_TRUE(map.covers(d));
    const glm::vec2 uv = map.to_uv(d);
    ASSERT_GE(uv.x, -1e-6f);
    ASSERT_LE(uv.x, 1.0f + 1e-6f);
    ASSERT_LE(glm::length(uv - glm::vec2(0.5f)), 0.5f + 1e-5f) << "inside the inscribed disk";
    const glm::vec3 back = map.to_direction(uv);
    EXPECT_NEAR(glm::length(back), 1.0f, 1e-5f);
    EXPECT_GT(glm::dot(back, d), 1.0f - 1e-6f);
  }
}

TEST_P(ParabolicCone, UvToDirectionAndBackRoundTrips) {
  const ParabolicMap map(GetParam());
  for (int i = 0; i <= 64; ++i) {
    for (int j = 0; j <= 64; ++j) {
      const glm::vec2 uv(static_cast<float>(i) / 64.0f, static_cast<float>(j) / 64.0f);
      if (glm::length(uv - glm::vec2(0.5f)) > 0.5f) {
        continue;
      }
      const glm::vec2 again = map.to_uv(map.to_direction(uv));
      EXPECT_NEAR(again.x, uv.x, 1e-5f);
      EXPECT_NEAR(again.y, uv.y, 1e-5f);
    }
  }
}

TEST_P(ParabolicCone, TheConeEdgeLandsOnTheDiskEdge) {
  const ParabolicMap map(GetParam());
  const float t = map.max_angle();
  const glm::vec2 uv = map.to_uv({std::sin(t), 0.0f, std::cos(t)});
  EXPECT_NEAR(uv.x, 1.0f, 1e-5f);
  EXPECT_NEAR(uv.y, 0.5f, 1e-6f);
  EXPECT_FALSE(map.covers({std::sin(t + 0.01f), 0.0f, std::cos(t + 0.01f)}));
}

TEST_P(ParabolicCone, TexelSolidAnglesAddUpToTheCone) {
  const ParabolicMap map(GetParam());
  const int r = 256;
  double total = 0.0;
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j < r; ++j) {
      const glm::vec2 uv((static_cast<float>(i) + 0.5f) / r, (static_cast<float>(j) + 0.5f) / r);
      if (glm::length(uv - glm::vec2(0.5f)) <= 0.5f) {
        total += map.texel_solid_angle(uv, r);
      }
    }
  }
  const double cone =
      2.0 * std::numbers::pi * (1.0 - std::cos(static_cast<double>(map.max_angle())));
  EXPECT_NEAR(total / cone, 1.0, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Cones, ParabolicCone,
                         ::testing::Values(kPi / 2.0f, kPi / 3.0f, kPi / 8.0f));

TEST(ParabolicMap, HemisphereRimTexelsCoverAQuarterOfTheCentre) {
  const ParabolicMap map(kPi / 2.0f);
  const float centre = map.texel_solid_angle({0.5f, 0.5f}, 256);
  const float rim = map.texel_solid_angle({1.0f, 0.5f}, 256);
  EXPECT_NEAR(rim / centre, 0.25f, 1e-5f);
}

TEST(CameraFrame, LooksAtTheCentreWithARightHandedImageFrame) {
  const glm::vec3 centre(0.1f, -0.2f, 0.3f);
  for (const glm::vec3 v : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, -1, 0),
                            glm::normalize(glm::vec3(1, 2, 3))}) {
    const auto f = lfr::lf::make_camera_frame(v, centre, 2.0f);
    EXPECT_NEAR(glm::length(f.position - (centre + 2.0f * v)), 0.0f, 1e-6f);
    const glm::vec3 c = f.point_to_camera(centre);
    EXPECT_NEAR(c.x, 0.0f, 1e-5f);
    EXPECT_NEAR(c.y, 0.0f, 1e-5f);
    EXPECT_NEAR(c.z, 2.0f, 1e-5f) << "the centre is straight ahead, 2 m away";
    const glm::mat3 m = f.to_camera;
    EXPECT_NEAR(glm::determinant(m), 1.0f, 1e-5f) << "a rotation, not a reflection";
  }
}

}  // namespace
