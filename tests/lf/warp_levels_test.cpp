#include "lfr/lf/render/warp_levels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>

#include "lfr/lf/storage/codec.hpp"

namespace {

using lfr::lf::kDepthEmpty;
using lfr::lf::ParabolicMap;
using lfr::lf::WarpLevels;

constexpr float kHalfPi = 1.5707963f;

// One 8x8 camera map (and a second, empty one) with known blocks.
struct Maps {
  std::vector<std::uint8_t> colour = std::vector<std::uint8_t>(2 * 64 * 3, 0);
  std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(2 * 64, kDepthEmpty);
  void set(std::uint32_t x, std::uint32_t y, std::uint16_t code, std::uint8_t grey) {
    depth[y * 8 + x] = code;
    for (int c = 0; c < 3; ++c) {
      colour[(y * 8 + x) * 3 + c] = grey;
    }
  }
};

TEST(WarpLevels, CoarserTexelsKeepTheNearestSurfaceAndTheSilhouette) {
  Maps m;
  // Block (0, 0): one surface, depths within the tolerance: averaged.
  m.set(0, 0, 1000, 100);
  m.set(1, 0, 1002, 110);
  m.set(0, 1, 1004, 120);
  m.set(1, 1, 1006, 130);
  // Block (1, 0): a near surface over a far one: the far texels are not averaged in.
  m.set(2, 0, 500, 200);
  m.set(3, 0, 502, 210);
  m.set(2, 1, 3000, 10);
  m.set(3, 1, 3000, 10);
  // Block (2, 0): one texel on the object only: outside the coarser silhouette.
  m.set(4, 0, 800, 50);
  // Block (3, 0): two of four: on it.
  m.set(6, 1, 900, 60);
  m.set(7, 1, 904, 70);
  const ParabolicMap map(kHalfPi);
  const WarpLevels levels(map, 8, 2, m.colour.data(), m.depth.data(), 10.0f);
  ASSERT_EQ(levels.level_count(), 1u) << "8 texels is the smallest map kept";
  // With 16x16 maps there is a second level; the same blocks in their top-left corner.
  std::vector<std::uint8_t> colour(2 * 256 * 3, 0);
  std::vector<std::uint16_t> depth(2 * 256, kDepthEmpty);
  for (std::uint32_t y = 0; y < 8; ++y) {
    for (std::uint32_t x = 0; x < 8; ++x) {
      depth[y * 16 + x] = m.depth[y * 8 + x];
      for (int c = 0; c < 3; ++c) {
        colour[(y * 16 + x) * 3 + c] = m.colour[(y * 8 + x) * 3 + c];
      }
    }
  }
  const WarpLevels chain(map, 16, 2, colour.data(), depth.data(), 10.0f);
  ASSERT_EQ(chain.level_count(), 2u);
  EXPECT_EQ(chain.resolution(1), 8u);
  EXPECT_EQ(chain.depth(0, 0).data(), depth.data()) << "level 0 is read in place";
  const auto d = chain.depth(1, 0);
  const auto c = chain.colour(1, 0);
  EXPECT_EQ(d[0], 1003);
  EXPECT_EQ(c[0], 115);
  EXPECT_EQ(d[1], 501) << "the near surface, never averaged with the far one";
  EXPECT_EQ(c[3], 205);
  EXPECT_EQ(d[2], kDepthEmpty) << "one texel in four is outside the silhouette";
  EXPECT_EQ(d[3], 902);
  EXPECT_EQ(chain.depth(1, 1)[0], kDepthEmpty) << "the empty camera stays empty";
  // Row spans: row 0 of the coarse map holds the object in texels 0, 1 and 3.
  EXPECT_EQ(chain.rows(1, 0)[0].first, 0u);
  EXPECT_EQ(chain.rows(1, 0)[0].last, 4u);
  EXPECT_EQ(chain.rows(1, 0)[1].first, chain.rows(1, 0)[1].last) << "an empty row";
  EXPECT_EQ(chain.rows(1, 1)[0].first, chain.rows(1, 1)[0].last);
}

TEST(WarpLevels, TexelDirectionsAndAnglesFollowTheParabolicMap) {
  std::vector<std::uint8_t> colour(64 * 64 * 3, 0);
  std::vector<std::uint16_t> depth(64 * 64, 100);
  const ParabolicMap map(kHalfPi);
  const WarpLevels levels(map, 64, 1, colour.data(), depth.data(), 1.0f);
  ASSERT_EQ(levels.level_count(), 4u) << "64, 32, 16 and 8 texels";
  for (std::uint32_t l = 0; l < levels.level_count(); ++l) {
    const std::uint32_t r = levels.resolution(l);
    const auto texels = levels.texels(l);
    ASSERT_EQ(texels.size(), std::size_t{r} * r);
    for (std::uint32_t y = 0; y < r; y += 3) {
      for (std::uint32_t x = 0; x < r; x += 3) {
        const auto& t = texels[y * r + x];
        const glm::vec2 uv((float(x) + 0.5f) / float(r), (float(y) + 0.5f) / float(r));
        EXPECT_NEAR(glm::length(t.direction - map.to_direction(uv)), 0.0f, 1e-6f);
        // The angle between neighbouring texel centres (a derivative against a difference:
        // close on fine levels, within 15 % on an 8x8 map).
        if (x + 1 < r) {
          const glm::vec2 next((float(x) + 1.5f) / float(r), uv.y);
          const float between =
              std::acos(std::min(1.0f, glm::dot(map.to_direction(uv), map.to_direction(next))));
          EXPECT_NEAR(t.angle, between, 0.15f * between) << "level " << l;
        }
      }
    }
  }
  // The centre texel of level l spans twice the angle of level l - 1's.
  const float a0 = levels.texels(0)[32 * 64 + 32].angle;
  const float a1 = levels.texels(1)[16 * 32 + 16].angle;
  EXPECT_NEAR(a1, 2.0f * a0, 0.02f * a1);
  EXPECT_GT(levels.bytes(), 0u);
}

}  // namespace
