#include "lfr/lf/geometry/icosphere.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <glm/geometric.hpp>

namespace {

using lfr::lf::Icosphere;

glm::vec3 random_direction(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  glm::vec3 d;
  do {
    d = {n(rng), n(rng), n(rng)};
  } while (glm::length(d) < 1e-3f);
  return glm::normalize(d);
}

class IcosphereLevel : public ::testing::TestWithParam<int> {};

TEST_P(IcosphereLevel, HasTheExpectedCountsAndEulerCharacteristic) {
  const int level = GetParam();
  const auto sphere = Icosphere::create(level).value();
  const std::size_t expected_vertices[] = {12, 42, 162, 642, 2562, 10242};
  EXPECT_EQ(sphere.vertices().size(), expected_vertices[level]);
  EXPECT_EQ(sphere.vertices().size(), lfr::lf::icosphere_vertex_count(level));
  EXPECT_EQ(sphere.triangles().size(), lfr::lf::icosphere_triangle_count(level));
  std::size_t edges2 = 0;
  for (std::uint32_t v = 0; v < sphere.vertices().size(); ++v) {
    edges2 += sphere.vertex_neighbours(v).size();
  }
  // V - E + F = 2 for a sphere.
  EXPECT_EQ(static_cast<long>(sphere.vertices().size()) - static_cast<long>(edges2 / 2) +
                static_cast<long>(sphere.triangles().size()),
            2);
}

TEST_P(IcosphereLevel, VerticesAreUnitAndTrianglesFaceOutwards) {
  const auto sphere = Icosphere::create(GetParam()).value();
  for (const auto& v : sphere.vertices()) {
    EXPECT_NEAR(glm::length(v), 1.0f, 1e-6f);
  }
  for (const auto& t : sphere.triangles()) {
    const glm::vec3 a = sphere.vertices()[t.v[0]];
    const glm::vec3 b = sphere.vertices()[t.v[1]];
    const glm::vec3 c = sphere.vertices()[t.v[2]];
    EXPECT_GT(glm::dot(glm::cross(b - a, c - a), a + b + c), 0.0f);
  }
}

TEST_P(IcosphereLevel, AdjacencyIsSymmetricAndConsistent) {
  const auto sphere = Icosphere::create(GetParam()).value();
  std::size_t five = 0;
  for (std::uint32_t v = 0; v < sphere.vertices().size(); ++v) {
    const auto ring = sphere.vertex_neighbours(v);
    ASSERT_TRUE(ring.size() == 5 || ring.size() == 6) << v;
    five += ring.size() == 5 ? 1 : 0;
    EXPECT_EQ(sphere.vertex_triangles(v).size(), ring.size());
    for (std::uint32_t u : ring) {
      const auto back = sphere.vertex_neighbours(u);
      EXPECT_NE(std::find(back.begin(), back.end(), v), back.end());
    }
  }
  EXPECT_EQ(five, 12u) << "only the icosahedron's own vertices have five neighbours";
  const auto tris = sphere.triangles();
  for (std::uint32_t t = 0; t < tris.size(); ++t) {
    for (std::size_t i = 0; i < 3; ++i) {
      const std::uint32_t u = sphere.triangle_neighbours(t)[i];
      ASSERT_NE(u, t);
      // u shares the two corners other than corner i.
      const std::set<std::uint32_t> mine = {tris[t].v[(i + 1) % 3], tris[t].v[(i + 2) % 3]};
      int shared = 0;
      for (std::uint32_t w : tris[u].v) {
        shared += mine.count(w) != 0 ? 1 : 0;
      }
      EXPECT_EQ(shared, 2) << t << "/" << i;
    }
  }
}

TEST_P(IcosphereLevel, LocateAgreesWithBruteForceOnRandomDirections) {
  const auto sphere = Icosphere::create(GetParam()).value();
  std::mt19937 rng(1234u + static_cast<unsigned>(GetParam()));
  // The table's answer is checked on many directions (it is cheap), the brute force on as many
  // as a fixed budget of direction x triangle tests allows: the same work at every level, a few
  // seconds under ThreadSanitizer and qemu where a fixed count cost a minute at the finest.
  constexpr int kDirections = 50000;
  const int brute_force_every =
      std::max(1, static_cast<int>(sphere.triangles().size() * kDirections / 10'000'000));
  int fallbacks = 0;
  int compared = 0;
  for (int i = 0; i < kDirections; ++i) {
    const glm::vec3 d = random_direction(rng);
    bool fallback = false;
    const auto fast = sphere.locate(d, &fallback);
    fallbacks += fallback ? 1 : 0;
    const float fast_depth = std::min({fast.weights[0], fast.weights[1], fast.weights[2]});
    ASSERT_GE(fast_depth, -1e-5f) << "direction " << i << " not inside the located triangle";
    EXPECT_NEAR(fast.weights[0] + fast.weights[1] + fast.weights[2], 1.0f, 1e-5f);
    if (i % brute_force_every != 0) {
      continue;
    }
    ++compared;
    // Same triangle, or (on a shared edge or corner) one that contains d just as well.
    const auto reference = sphere.locate_brute_force(d);
    if (fast.triangle != reference.triangle) {
      const float ref_depth =
          std::min({reference.weights[0], reference.weights[1], reference.weights[2]});
      ASSERT_LT(ref_depth, 1e-4f) << "a different triangle, away from any edge";
    }
  }
  EXPECT_GE(compared, 400) << "too few directions against the brute force";
  EXPECT_LT(fallbacks, kDirections / 1000) << "the table should almost always answer by itself";
}

INSTANTIATE_TEST_SUITE_P(AllLevels, IcosphereLevel, ::testing::Range(0, 6));

TEST(Icosphere, WeightsReproduceTheDirectionOnTheTrianglePlane) {
  const auto sphere = Icosphere::create(3).value();
  std::mt19937 rng(99);
  for (int i = 0; i < 1000; ++i) {
    const glm::vec3 d = random_direction(rng);
    const auto h = sphere.locate(d);
    const glm::vec3 p = h.weights[0] * sphere.vertices()[h.vertices[0]] +
                        h.weights[1] * sphere.vertices()[h.vertices[1]] +
                        h.weights[2] * sphere.vertices()[h.vertices[2]];
    EXPECT_GT(glm::dot(glm::normalize(p), d), 1.0f - 1e-5f);
  }
}

TEST(Icosphere, AtAVertexTheWeightIsAllOnThatCamera) {
  const auto sphere = Icosphere::create(2).value();
  for (std::uint32_t v = 0; v < sphere.vertices().size(); ++v) {
    const auto h = sphere.locate(sphere.vertices()[v]);
    float w = 0.0f;
    for (int k = 0; k < 3; ++k) {
      if (h.vertices[static_cast<std::size_t>(k)] == v) {
        w = h.weights[static_cast<std::size_t>(k)];
      }
    }
    EXPECT_NEAR(w, 1.0f, 1e-4f) << v;
  }
}

TEST(Icosphere, LevelOutsideTheSupportedRangeIsRefused) {
  EXPECT_EQ(Icosphere::create(-1).error(), lfr::lf::Error::invalid_argument);
  EXPECT_EQ(Icosphere::create(6).error(), lfr::lf::Error::invalid_argument);
}

TEST(Icosphere, LookupTableStaysSmall) {
  const auto sphere = Icosphere::create(5).value();
  EXPECT_LE(sphere.table_max_candidates(), 16u);
}

}  // namespace
