#include "lfr/lf/offline/acquisition.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "lfr/lf/geometry/camera_frame.hpp"
#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/lf/geometry/parabolic_map.hpp"
#include "mesh_support.hpp"

namespace {

using lfr::lf::AcquisitionOptions;

std::uint16_t depth_code_at(const lfr::lf::AcquiredLightField& lf, std::uint32_t cam,
                            std::size_t i) {
  const std::size_t r2 = std::size_t{lf.info.resolution} * lf.info.resolution;
  std::uint16_t code = 0;
  std::memcpy(&code, lf.depth.data() + (cam * r2 + i) * 2, 2);
  return code;
}

float decode(const lfr::lf::LightFieldInfo& info, std::uint16_t code) {
  return info.depth_near +
         static_cast<float>(code) / lfr::lf::kDepthMaxCode * (info.depth_far - info.depth_near);
}

// Ray-sphere distance, or -1 for a miss.
float sphere_hit(const glm::vec3& o, const glm::vec3& d, const glm::vec3& c, float r) {
  const glm::vec3 oc = o - c;
  const float b = glm::dot(oc, d);
  const float disc = b * b - (glm::dot(oc, oc) - r * r);
  return disc < 0.0f ? -1.0f : -b - std::sqrt(disc);
}

TEST(Acquisition, DepthAndCoverageMatchTheAnalyticSphere) {
  const glm::vec3 centre(0.05f, -0.02f, 0.4f);
  const float radius = 0.1f;
  const auto mesh = lfr::testing::sphere_mesh(centre, radius, 5);
  AcquisitionOptions o;
  o.level = 1;
  o.resolution = 32;
  o.name = "sphere";
  const auto lf = lfr::lf::acquire(mesh, o).value();
  const auto& info = lf.info;
  EXPECT_EQ(info.cameras, 42u);
  EXPECT_NEAR(info.object_radius, radius, radius * 0.01f);
  EXPECT_NEAR(info.camera_radius, 2.0f * info.object_radius, 1e-6f);
  EXPECT_EQ(info.object_name(), "sphere");
  const auto sphere = lfr::lf::Icosphere::create(1).value();
  const lfr::lf::ParabolicMap map(info.max_angle);
  int hits = 0;
  int disagreements = 0;
  for (std::uint32_t cam = 0; cam < info.cameras; ++cam) {
    const auto frame =
        lfr::lf::make_camera_frame(sphere.vertices()[cam], info.centre, info.camera_radius);
    for (std::uint32_t y = 0; y < o.resolution; ++y) {
      for (std::uint32_t x = 0; x < o.resolution; ++x) {
        const glm::vec2 uv((x + 0.5f) / o.resolution, (y + 0.5f) / o.resolution);
        const glm::vec3 d = glm::transpose(frame.to_camera) * map.to_direction(uv);
        const bool in_disk = glm::length(uv - glm::vec2(0.5f)) <= 0.5f;
        const float expected = in_disk ? sphere_hit(frame.position, d, centre, radius) : -1.0f;
        const std::uint16_t code = depth_code_at(lf, cam, y * o.resolution + x);
        if ((expected > 0.0f) != (code != lfr::lf::kDepthEmpty)) {
          ++disagreements;  // only at the silhouette, where tessellation shaves the sphere
          continue;
        }
        if (code != lfr::lf::kDepthEmpty) {
          ++hits;
          // Away from grazing angles (where a facet's flatness is stretched along the ray),
          // tessellation (level 5) and 16-bit quantisation stay well under 0.2 mm.
          const glm::vec3 normal = glm::normalize(frame.position + expected * d - centre);
          if (-glm::dot(normal, d) > 0.3f) {
            EXPECT_NEAR(decode(info, code), expected, 2e-4f);
          }
        }
      }
    }
  }
  EXPECT_GT(hits, 42 * 32 * 32 / 4);
  EXPECT_LT(disagreements, hits / 50);
}

TEST(Acquisition, EveryCameraSeesTheWholeObjectInsideItsCone) {
  const auto mesh = lfr::testing::sphere_mesh({0, 0, 0}, 0.2f, 3);
  AcquisitionOptions o;
  o.level = 0;
  o.resolution = 64;
  const auto lf = lfr::lf::acquire(mesh, o).value();
  // The disk's rim ring must be empty: the fitted cone leaves a margin around the silhouette.
  for (std::uint32_t cam = 0; cam < lf.info.cameras; ++cam) {
    for (std::uint32_t x = 0; x < 64; ++x) {
      EXPECT_EQ(depth_code_at(lf, cam, 32 * 64 + 0), lfr::lf::kDepthEmpty);
      EXPECT_EQ(depth_code_at(lf, cam, x), lfr::lf::kDepthEmpty);
    }
    EXPECT_NE(depth_code_at(lf, cam, 32 * 64 + 32), lfr::lf::kDepthEmpty) << "centre hits";
  }
}

TEST(Acquisition, ColoursComeFromTheSurface) {
  const auto mesh = lfr::testing::sphere_mesh({0, 0, 0}, 0.2f, 4);
  AcquisitionOptions o;
  o.level = 0;
  o.resolution = 16;
  const auto lf = lfr::lf::acquire(mesh, o).value();
  const auto sphere = lfr::lf::Icosphere::create(0).value();
  // The centre texel looks straight at the point of the sphere facing the camera, whose
  // colour is its direction * 0.5 + 0.5.
  for (std::uint32_t cam = 0; cam < 12; ++cam) {
    const std::size_t i = (cam * 16 * 16 + 8 * 16 + 8) * 3;
    const glm::vec3 expected = sphere.vertices()[cam] * 0.5f + 0.5f;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(static_cast<float>(lf.colour[i + static_cast<std::size_t>(k)]) / 255.0f,
                  expected[k], 0.06f)
          << cam;
    }
  }
}

// A small acquisition of a small ball: 42 cameras of 16x16 texels.
lfr::lf::Mesh small_ball() {
  return lfr::testing::sphere_mesh({0, 0, 0}, 0.2f, 3);
}

AcquisitionOptions small_acquisition_options() {
  AcquisitionOptions o;
  o.level = 1;
  o.resolution = 16;
  return o;
}

TEST(Acquisition, ThreadCountDoesNotChangeTheResult) {
  const auto mesh = small_ball();
  AcquisitionOptions o = small_acquisition_options();
  o.depth_noise = 0.01f;
  o.threads = 1;
  const auto one = lfr::lf::acquire(mesh, o).value();
  o.threads = 2;
  const auto two = lfr::lf::acquire(mesh, o).value();
  EXPECT_EQ(one.colour, two.colour);
  EXPECT_EQ(one.depth, two.depth);
}

// Progress comes on the caller's thread, camera counts rising to all of them.
TEST(Acquisition, ReportsProgressOnTheCallingThreadUpToEveryCamera) {
  const auto mesh = small_ball();
  AcquisitionOptions o = small_acquisition_options();
  o.threads = 2;
  std::vector<std::uint32_t> counts;
  bool elsewhere = false;
  const auto caller = std::this_thread::get_id();
  o.progress = [&](std::uint32_t done, std::uint32_t total) {
    elsewhere = elsewhere || std::this_thread::get_id() != caller || total != 42;
    counts.push_back(done);
  };
  const auto lf = lfr::lf::acquire(mesh, o).value();
  EXPECT_FALSE(elsewhere);
  ASSERT_FALSE(counts.empty());
  EXPECT_EQ(counts.back(), 42u);
  EXPECT_TRUE(std::is_sorted(counts.begin(), counts.end()));
  EXPECT_EQ(std::adjacent_find(counts.begin(), counts.end()), counts.end()) << "no repeats";
}

TEST(Acquisition, DepthNoiseHasTheRequestedSpread) {
  const auto mesh = lfr::testing::sphere_mesh({0, 0, 0}, 0.5f, 4);
  AcquisitionOptions o;
  o.level = 1;
  o.resolution = 32;
  const auto clean = lfr::lf::acquire(mesh, o).value();
  o.depth_noise = 0.004f;  // 4 mm at 1 m
  const auto noisy = lfr::lf::acquire(mesh, o).value();
  double sum2 = 0.0;
  double expected2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < clean.depth.size() / 2; ++i) {
    std::uint16_t a = 0;
    std::uint16_t b = 0;
    std::memcpy(&a, clean.depth.data() + i * 2, 2);
    std::memcpy(&b, noisy.depth.data() + i * 2, 2);
    if (a == lfr::lf::kDepthEmpty || b == lfr::lf::kDepthEmpty) {
      continue;
    }
    const double da = decode(clean.info, a);
    const double db = decode(noisy.info, b);
    sum2 += (db - da) * (db - da);
    const double sigma = 0.004 * da * da;
    expected2 += sigma * sigma;
    ++n;
  }
  ASSERT_GT(n, 1000u);
  EXPECT_NEAR(std::sqrt(sum2 / n) / std::sqrt(expected2 / n), 1.0, 0.1);
}

TEST(Acquisition, RefusesBadOptions) {
  const auto mesh = lfr::testing::sphere_mesh({0, 0, 0}, 0.2f, 1);
  AcquisitionOptions o;
  o.camera_distance = 0.9f;
  EXPECT_EQ(lfr::lf::acquire(mesh, o).error(), lfr::lf::Error::invalid_argument);
  o = {};
  o.level = 7;
  EXPECT_FALSE(lfr::lf::acquire(mesh, o).has_value());
  o = {};
  o.resolution = 10;
  EXPECT_FALSE(lfr::lf::acquire(mesh, o).has_value());
  EXPECT_FALSE(lfr::lf::acquire(lfr::lf::Mesh{}, AcquisitionOptions{}).has_value());
}

}  // namespace
