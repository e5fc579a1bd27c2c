#include "lfr/lf/render/warp_levels.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "lfr/lf/storage/codec.hpp"

namespace {

using lfr::lf::kDepthEmpty;
using lfr::lf::ParabolicMap;
using lfr::lf::WarpLevels;

constexpr float kHalfPi = 1.5707963f;

// Known 2x2 blocks of an 8x8 depth map, made a level coarser.
TEST(WarpLevels, CoarserTexelsKeepTheNearestSurfaceAndTheSilhouette) {
  std::vector<std::uint16_t> depth(64, kDepthEmpty);
  const auto set = [&](std::uint32_t x, std::uint32_t y, std::uint16_t code) {
    depth[y * 8 + x] = code;
  };
  // Block (0, 0): one surface, depths within the tolerance: averaged.
  set(0, 0, 1000);
  set(1, 0, 1002);
  set(0, 1, 1004);
  set(1, 1, 1006);
  // Block (1, 0): a near surface over a far one: the far texels are not averaged in.
  set(2, 0, 500);
  set(3, 0, 502);
  set(2, 1, 3000);
  set(3, 1, 3000);
  // Block (2, 0): one texel on the object only: outside the coarser silhouette.
  set(4, 0, 800);
  // Block (3, 0): two of four: on it.
  set(6, 1, 900);
  set(7, 1, 904);
  std::vector<std::uint16_t> coarse(16, 0);
  WarpLevels::coarsen(depth, 8, coarse, 10, {0, 0, 4, 4});
  EXPECT_EQ(coarse[0], 1003);
  EXPECT_EQ(coarse[1], 501) << "the near surface, never averaged with the far one";
  EXPECT_EQ(coarse[2], kDepthEmpty) << "one texel in four is outside the silhouette";
  EXPECT_EQ(coarse[3], 902);
  for (std::size_t i = 4; i < 16; ++i) {
    EXPECT_EQ(coarse[i], kDepthEmpty) << "empty blocks stay empty: " << i;
  }
  // Row spans: row 0 of the coarse map holds the object in texels 0, 1 and 3.
  std::vector<WarpLevels::Span> rows(4);
  WarpLevels::row_spans(coarse, 4, rows, {0, 0, 4, 4});
  EXPECT_EQ(rows[0].first, 0u);
  EXPECT_EQ(rows[0].last, 4u);
  EXPECT_EQ(rows[1].first, rows[1].last) << "an empty row";
  // The levels kept: down to 8 texels a side.
  const ParabolicMap map(kHalfPi);
  EXPECT_EQ(WarpLevels(map, 8).level_count(), 1u);
  EXPECT_EQ(WarpLevels(map, 16).level_count(), 2u);
  EXPECT_EQ(WarpLevels(map, 16).resolution(1), 8u);
}

// The rule written out plainly, against coarsen()'s vector path and its scalar twin (a 22-texel
// map: 8 coarse texels a row four at a time, 3 one by one) and coarsen_block(), on random codes:
// near surfaces over far ones, empty texels, codes near the top of the range.
TEST(WarpLevels, CoarsenFollowsTheRuleOnRandomMaps) {
  std::mt19937 rng(7);
  constexpr std::uint32_t kFine = 22;
  constexpr std::uint32_t kTolerance = 40;
  std::vector<std::uint16_t> fine(kFine * kFine);
  for (int trial = 0; trial < 50; ++trial) {
    const std::uint32_t base = std::uniform_int_distribution<std::uint32_t>(0, 65400)(rng);
    for (auto& c : fine) {
      const std::uint32_t pick = std::uniform_int_distribution<std::uint32_t>(0, 9)(rng);
      const std::uint32_t spread = pick < 3 ? 2 * kTolerance : (pick < 8 ? kTolerance : 200);
      c = pick == 9 ? kDepthEmpty
                    : static_cast<std::uint16_t>(std::min<std::uint32_t>(
                          base + std::uniform_int_distribution<std::uint32_t>(0, spread)(rng),
                          lfr::lf::kDepthMaxCode));
    }
    std::vector<std::uint16_t> got(kFine / 2 * kFine / 2);
    WarpLevels::coarsen(fine, kFine, got, kTolerance, {0, 0, kFine / 2, kFine / 2});
    // The block at (4, 8) as coarsen_block() makes it, and the scalar rule's texel.
    std::uint16_t block[16];
    for (std::uint32_t i = 0; i < 16; ++i) {
      block[i] = fine[(8 + i / 4) * kFine + 4 + i % 4];
    }
    std::uint16_t quad[4];
    WarpLevels::coarsen_block(block, kTolerance, quad);
    for (std::uint32_t i = 0; i < 4; ++i) {
      EXPECT_EQ(quad[i], got[(4 + i / 2) * (kFine / 2) + 2 + i % 2]) << "block texel " << i;
    }
    EXPECT_EQ(WarpLevels::coarse_texel(block[0], block[1], block[4], block[5], kTolerance),
              quad[0]);
    for (std::uint32_t y = 0; y < kFine / 2; ++y) {
      for (std::uint32_t x = 0; x < kFine / 2; ++x) {
        std::vector<std::uint32_t> on;
        for (const std::uint32_t t :
             {(2 * y) * kFine + 2 * x, (2 * y) * kFine + 2 * x + 1, (2 * y + 1) * kFine + 2 * x,
              (2 * y + 1) * kFine + 2 * x + 1}) {
          if (fine[t] != kDepthEmpty) {
            on.push_back(fine[t]);
          }
        }
        std::uint16_t want = kDepthEmpty;
        if (on.size() >= 2) {
          const std::uint32_t nearest = *std::min_element(on.begin(), on.end());
          double sum = 0.0;
          int kept = 0;
          for (const std::uint32_t c : on) {
            if (c <= nearest + kTolerance) {
              sum += c;
              ++kept;
            }
          }
          want = static_cast<std::uint16_t>(std::floor(sum / kept + 0.5));
        }
        ASSERT_EQ(got[y * (kFine / 2) + x], want) << "trial " << trial << " at " << x << ", " << y;
      }
    }
  }
}

TEST(WarpLevels, TexelDirectionsAndAnglesFollowTheParabolicMap) {
  const ParabolicMap map(kHalfPi);
  const WarpLevels levels(map, 64);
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
