#include "lfr/lf/offline/mesh.hpp"

#include <gtest/gtest.h>

#include <random>

#include <glm/geometric.hpp>

#include "lfr/lf/offline/mesh_bvh.hpp"
#include "mesh_support.hpp"

namespace {

using lfr::lf::Mesh;
using lfr::lf::MeshBvh;
using lfr::lf::Texture;

TEST(Texture, SamplesTexelCentresExactlyAndBlendsBetween) {
  Texture t;
  t.width = 2;
  t.height = 1;
  t.rgb = {0, 0, 0, 255, 255, 255};
  EXPECT_NEAR(t.sample({0.25f, 0.5f}).r, 0.0f, 1e-6f);
  EXPECT_NEAR(t.sample({0.75f, 0.5f}).g, 1.0f, 1e-6f);
  EXPECT_NEAR(t.sample({0.5f, 0.5f}).b, 0.5f, 1e-6f);
  // Wraps: u = 1.25 is u = 0.25.
  EXPECT_NEAR(t.sample({1.25f, 0.5f}).r, 0.0f, 1e-6f);
  EXPECT_NEAR(t.sample({-0.25f, 0.5f}).r, 1.0f, 1e-6f);
}

TEST(Mesh, BoundingSphereHoldsEveryVertexAndIsTight) {
  const glm::vec3 centre(0.3f, -0.1f, 2.0f);
  const Mesh m = lfr::testing::sphere_mesh(centre, 0.25f, 3);
  const auto s = m.bounding_sphere();
  for (const auto& p : m.positions) {
    EXPECT_LE(glm::distance(p, s.centre), s.radius);
  }
  EXPECT_LT(s.radius, 0.25f * 1.02f);
  EXPECT_LT(glm::distance(s.centre, centre), 0.01f);
}

TEST(Mesh, ConsistencyCheckCatchesBadIndices) {
  Mesh m = lfr::testing::sphere_mesh({}, 1.0f, 0);
  EXPECT_TRUE(m.is_consistent());
  m.triangles[3][1] = 999;
  EXPECT_FALSE(m.is_consistent());
  m = lfr::testing::sphere_mesh({}, 1.0f, 0);
  m.triangle_materials[0] = 4;
  EXPECT_FALSE(m.is_consistent());
  m = lfr::testing::sphere_mesh({}, 1.0f, 0);
  m.colours.pop_back();
  EXPECT_FALSE(m.is_consistent());
}

// Reference: every triangle, Moeller-Trumbore in double precision.
std::optional<std::pair<double, std::uint32_t>> brute_force(const Mesh& m, const glm::dvec3& o,
                                                            const glm::dvec3& d) {
  std::optional<std::pair<double, std::uint32_t>> best;
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
    const glm::dvec3 a = m.positions[m.triangles[t][0]];
    const glm::dvec3 e1 = glm::dvec3(m.positions[m.triangles[t][1]]) - a;
    const glm::dvec3 e2 = glm::dvec3(m.positions[m.triangles[t][2]]) - a;
    const glm::dvec3 p = glm::cross(d, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-18) {
      continue;
    }
    const glm::dvec3 s = o - a;
    const double u = glm::dot(s, p) / det;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(d, q) / det;
    const double dist = glm::dot(e2, q) / det;
    if (u >= 0 && v >= 0 && u + v <= 1 && dist > 0 && (!best || dist < best->first)) {
      best = {{dist, t}};
    }
  }
  return best;
}

TEST(MeshBvh, AgreesWithBruteForceOnARandomTriangleSoup) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Mesh m;
  for (int t = 0; t < 500; ++t) {
    const glm::vec3 c(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k) {
      m.positions.push_back(c + 0.15f * glm::vec3(u(rng), u(rng), u(rng)));
    }
    m.triangles.push_back({static_cast<std::uint32_t>(3 * t), static_cast<std::uint32_t>(3 * t + 1),
                           static_cast<std::uint32_t>(3 * t + 2)});
    m.triangle_materials.push_back(0);
  }
  m.materials.push_back({});
  const MeshBvh bvh(m);
  EXPECT_GT(bvh.node_count(), 100u);
  int hits = 0;
  for (int i = 0; i < 3000; ++i) {
    const glm::vec3 o = 3.0f * glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
    const glm::vec3 target(0.8f * u(rng), 0.8f * u(rng), 0.8f * u(rng));
    const glm::vec3 d = glm::normalize(target - o);
    const auto fast = bvh.intersect(o, d, 100.0f);
    const auto ref = brute_force(m, o, d);
    ASSERT_EQ(fast.has_value(), ref.has_value()) << i;
    if (fast) {
      ++hits;
      EXPECT_NEAR(fast->t, ref->first, 1e-4) << i;
      const auto& tri = m.triangles[fast->triangle];
      const glm::vec3 p = m.positions[tri[0]] * (1 - fast->b1 - fast->b2) +
                          m.positions[tri[1]] * fast->b1 + m.positions[tri[2]] * fast->b2;
      EXPECT_LT(glm::distance(p, o + fast->t * d), 1e-4f);
    }
  }
  EXPECT_GT(hits, 300);
}

TEST(MeshBvh, RespectsTheDistanceLimitAndMisses) {
  const Mesh m = lfr::testing::sphere_mesh({0, 0, 0}, 1.0f, 2);
  const MeshBvh bvh(m);
  const glm::vec3 o(0, 0, -5);
  const glm::vec3 d(0, 0, 1);
  ASSERT_TRUE(bvh.intersect(o, d, 10.0f).has_value());
  EXPECT_NEAR(bvh.intersect(o, d, 10.0f)->t, 4.0f, 0.01f);
  EXPECT_FALSE(bvh.intersect(o, d, 3.5f).has_value());
  EXPECT_FALSE(bvh.intersect(o, glm::vec3(0, 1, 0), 10.0f).has_value());
}

}  // namespace
