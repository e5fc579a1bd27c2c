#include "lfr/lf/offline/mesh_rasteriser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "lfr/lf/offline/mesh_renderer.hpp"
#include "mesh_support.hpp"

namespace {
namespace mesh_rasteriser_test {

using lfr::lf::MeshRasteriser;

using lfr::testing::Image;

struct Agreement {
  double mask_agree;     // fraction of pixels with the same mask
  double max_depth_rel;  // largest |dz| / z where both cover
  double mean_abs_rgb;   // levels, where both cover
  std::size_t covered;
};

Agreement agree(const Image& a, const Image& b) {
  std::size_t same = 0;
  std::size_t both = 0;
  double depth = 0;
  double rgb = 0;
  for (std::size_t i = 0; i < a.mask.size(); ++i) {
    same += a.mask[i] == b.mask[i] ? 1 : 0;
    if (a.mask[i] != 0 && b.mask[i] != 0) {
      ++both;
      depth = std::max(depth, double(std::abs(a.depth[i] - b.depth[i]) / a.depth[i]));
      for (std::size_t c = 0; c < 3; ++c) {
        rgb += std::abs(double(a.rgb[i * 3 + c]) - double(b.rgb[i * 3 + c]));
      }
    }
  }
  return {double(same) / double(a.mask.size()), depth,
          rgb / double(std::max<std::size_t>(both, 1) * 3), both};
}

lfr::lf::Mesh three_balls() {
  auto mesh = lfr::testing::sphere_mesh({0.0f, 0.0f, 0.0f}, 0.06f, 3);
  lfr::testing::append_mesh(mesh, lfr::testing::sphere_mesh({0.07f, 0.02f, 0.03f}, 0.035f, 3));
  lfr::testing::append_mesh(mesh, lfr::testing::sphere_mesh({-0.05f, 0.06f, -0.04f}, 0.03f, 3));
  return mesh;
}

// A 1 m square on z = 0 with a 16 x 16 checker texture: affine (not perspective-correct)
// texturing bends its lines under a slanted view, which the ray caster does not.
lfr::lf::Mesh checker_quad() {
  lfr::lf::Mesh m;
  m.positions = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0}};
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.triangle_materials = {0, 0};
  lfr::lf::Texture t;
  t.width = 64;
  t.height = 64;
  for (std::uint32_t y = 0; y < 64; ++y) {
    for (std::uint32_t x = 0; x < 64; ++x) {
      const bool on = ((x / 4) + (y / 4)) % 2 == 0;
      t.rgb.insert(t.rgb.end(),
                   {std::uint8_t(on ? 230 : 20), std::uint8_t(on ? 200 : 40), std::uint8_t(x * 4)});
    }
  }
  m.textures.push_back(std::move(t));
  m.materials.push_back({glm::vec3(0.8f), 0});
  return m;
}

Agreement compare_with_ray_caster(const lfr::lf::Mesh& mesh, const lfr::lf::Pose& pose,
                                  int samples = 1) {
  const lfr::lf::Intrinsics k{110.0f, 110.0f, 60.0f, 45.0f, 120, 90};
  auto raster = MeshRasteriser::create(mesh, k.width, k.height, samples).value();
  const lfr::lf::MeshRenderer rays(mesh);
  Image a(k.pixels());
  Image b(k.pixels());
  EXPECT_TRUE(rays.render(k, pose, a.buffers(), samples));
  EXPECT_TRUE(raster.render(k, pose, b.buffers(), samples));
  return agree(a, b);
}

TEST(MeshRasteriser, DrawsWhatTheRayCasterSeesFromManyViewpoints) {
  const auto mesh = three_balls();
  for (int v = 0; v < 10; ++v) {
    const float a = 2.39996f * float(v);
    const float z = 1.0f - 2.0f * (float(v) + 0.5f) / 10.0f;
    const glm::vec3 dir(std::cos(a) * std::sqrt(1 - z * z), std::sin(a) * std::sqrt(1 - z * z), z);
    const auto pose = lfr::lf::Pose::look_at(0.35f * dir, {0, 0, 0}, {0.2f, 1, 0.1f});
    const auto g = compare_with_ray_caster(mesh, pose);
    // Pixels whose centre lies within rounding of a silhouette edge may differ.
    EXPECT_GT(g.mask_agree, 0.998) << v;
    EXPECT_LT(g.max_depth_rel, 1e-4) << v;
    EXPECT_LT(g.mean_abs_rgb, 0.2) << v;
    EXPECT_GT(g.covered, 1000u) << v;
  }
}

TEST(MeshRasteriser, TexturesPerspectiveCorrectly) {
  const auto mesh = checker_quad();
  // Grazing: the far side of the square is three times as far as the near side.
  const auto pose = lfr::lf::Pose::look_at({0.0f, -1.1f, 0.45f}, {0, 0.05f, 0}, {0, 0, -1});
  const auto g = compare_with_ray_caster(mesh, pose);
  EXPECT_GT(g.covered, 3000u);
  EXPECT_GT(g.mask_agree, 0.998);
  EXPECT_LT(g.max_depth_rel, 1e-4);
  EXPECT_LT(g.mean_abs_rgb, 1.0) << "an affine texture lookup is off by tens of levels here";
}

TEST(MeshRasteriser, SupersamplingMatchesTheRayCaster) {
  const auto g = compare_with_ray_caster(
      checker_quad(), lfr::lf::Pose::look_at({0.2f, -0.9f, 0.7f}, {0, 0, 0}, {0, 0, -1}), 3);
  EXPECT_GT(g.mask_agree, 0.998);
  EXPECT_LT(g.mean_abs_rgb, 1.0);
}

TEST(MeshRasteriser, ClipsTrianglesBehindTheCamera) {
  // Inside a ball looking out: most triangles cross the camera's plane.
  const auto mesh = lfr::testing::sphere_mesh({0, 0, 0}, 0.5f, 3);
  const auto pose = lfr::lf::Pose::look_at({0.1f, 0.05f, 0.0f}, {1, 0.2f, 0.3f}, {0, 1, 0});
  const auto g = compare_with_ray_caster(mesh, pose);
  EXPECT_EQ(g.covered, 120u * 90u) << "every pixel sees the inside of the ball";
  EXPECT_LT(g.max_depth_rel, 1e-4);
  EXPECT_LT(g.mean_abs_rgb, 0.2);
}

TEST(MeshRasteriser, RefusesWhatItWasNotMadeFor) {
  const auto mesh = lfr::testing::sphere_mesh({0, 0, 0}, 0.1f, 1);
  EXPECT_FALSE(MeshRasteriser::create(mesh, 0, 10));
  EXPECT_FALSE(MeshRasteriser::create(mesh, 10, 10, 9));
  auto broken = mesh;
  broken.triangles.push_back({0, 1, 100000});
  broken.triangle_materials.push_back(0);
  EXPECT_FALSE(MeshRasteriser::create(broken, 10, 10));
  auto raster = MeshRasteriser::create(mesh, 32, 32, 2).value();
  std::vector<std::uint8_t> rgb(64 * 64 * 3);
  const lfr::lf::Pose pose = lfr::lf::Pose::look_at({0, 0, -1}, {0, 0, 0}, {0, 1, 0});
  EXPECT_EQ(raster.render({50, 50, 32, 32, 64, 64}, pose, {rgb, {}, {}}).error(),
            lfr::lf::Error::invalid_argument)
      << "larger than the capacity";
  std::vector<std::uint8_t> small(32 * 32 * 3);
  EXPECT_FALSE(raster.render({50, 50, 16, 16, 32, 32}, pose, {small, {}, {}}, 3));
  EXPECT_TRUE(raster.render({50, 50, 16, 16, 32, 32}, pose, {small, {}, {}}, 2));
}

}  // namespace mesh_rasteriser_test
}  // namespace
