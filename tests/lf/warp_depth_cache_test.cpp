// The CPU warp's depth cache (internal to lf): how many maps it makes again from view to view,
// counted, not timed.
#include "render/warp_depth_cache.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "lfr/lf/offline/codec_encoder.hpp"
#include "lfr/lf/render/depth_pyramid.hpp"
#include "mesh_support.hpp"
#include "render/ray_cast_geometry.hpp"

namespace {

using lfr::lf::WarpLevels;
using lfr::lf::detail::WarpDepthCache;

// Requests `keys` in rounds as CpuWarp does (a round as full as the cache lets it), filling
// what each round leaves to make; returns the maps made.
std::size_t request_all(WarpDepthCache& cache, const std::vector<WarpDepthCache::Key>& keys) {
  std::size_t made = 0;
  for (std::size_t first = 0; first < keys.size();) {
    cache.begin();
    std::size_t n = 0;
    while (first + n < keys.size() && cache.request(keys[first + n])) {
      ++n;
    }
    for (std::size_t i = 0; i < cache.fills(); ++i) {
      cache.fill(i, 0);
    }
    made += cache.fills();
    first += n;
  }
  return made;
}

TEST(WarpDepthCache, HoldsAShareOfTheCamerasThatDoesNotShrinkWithTheirNumber) {
  EXPECT_EQ(WarpDepthCache::slots_for(162), WarpDepthCache::kMinSlots);
  EXPECT_EQ(WarpDepthCache::slots_for(642), 48u);
  EXPECT_EQ(WarpDepthCache::slots_for(2562), 192u);
  EXPECT_EQ(WarpDepthCache::slots_for(10242), 766u);
}

// 2562 cameras (the finest light fields lfr stores): a view warps ~72 of them (the duck at
// 128x128), more than 48 slots held, so least-recently-used eviction made every one again at
// every view, even for candidates around one pose. Now the cache keeps them; and a rectangle
// that grew is made with a margin, so that the next view moved a little further needs no map
// made again.
TEST(WarpDepthCache, KeepsAViewsCamerasAndAMarginAroundARectangleThatGrew) {
  const auto lf =
      lfr::testing::acquire_file(lfr::testing::sphere_mesh({0.0f, 0.0f, 0.0f}, 0.1f, 3), 4, 16);
  const auto prepared = lfr::lf::PreparedLightField::create(lf->file()).value();
  ASSERT_EQ(prepared->info().cameras, 2562u);
  WarpDepthCache cache(*prepared, 1);
  ASSERT_EQ(cache.slots(), 192u);
  std::vector<WarpDepthCache::Key> keys;
  for (std::uint16_t cam = 0; cam < 80; ++cam) {
    keys.push_back({cam, 1, WarpLevels::Rect{2, 2, 6, 6}});  // level 1: 8x8 texels
  }
  EXPECT_EQ(request_all(cache, keys), 80u) << "each made once";
  EXPECT_EQ(request_all(cache, keys), 0u) << "the same view again: all held";
  // Camera 0's rectangle a texel wider: made again, over it and a margin around it...
  keys[0].rect = {1, 2, 6, 6};
  EXPECT_EQ(request_all(cache, keys), 1u);
  // ...which holds the next step in every direction.
  keys[0].rect = {0, 1, 7, 7};
  EXPECT_EQ(request_all(cache, keys), 0u);
  // 200 cameras, more than the slots: made in two rounds, each map once (but camera 0's, whose
  // margin made it whole).
  std::vector<WarpDepthCache::Key> many;
  for (std::uint16_t cam = 0; cam < 200; ++cam) {
    many.push_back({cam, 1, WarpLevels::Rect{0, 0, 8, 8}});
  }
  EXPECT_EQ(request_all(cache, many), 199u);
}

// A request far from what its slot holds (another view of the camera, not a candidate moved a
// little) is made as asked: the union of the two would cost a map most of whose texels
// neither view uses. Requests near what it holds grow it as before.
TEST(WarpDepthCache, MakesARectangleFarFromWhatItHoldsAsAskedNotOverBoth) {
  const auto lf =
      lfr::testing::acquire_file(lfr::testing::sphere_mesh({0.0f, 0.0f, 0.0f}, 0.1f, 3), 2, 64);
  const auto prepared = lfr::lf::PreparedLightField::create(lf->file()).value();
  WarpDepthCache cache(*prepared, 1);
  // Level 1: 32x32 texels, a growth margin of 4.
  std::vector<WarpDepthCache::Key> keys{{0, 1, WarpLevels::Rect{0, 0, 8, 8}}};
  EXPECT_EQ(request_all(cache, keys), 1u);
  keys[0].rect = {20, 20, 28, 28};  // the far corner: made alone...
  EXPECT_EQ(request_all(cache, keys), 1u);
  keys[0].rect = {0, 0, 8, 8};  // ...so the first is not held any more
  EXPECT_EQ(request_all(cache, keys), 1u);
  keys[0].rect = {2, 2, 10, 10};  // overlapping: over both and the margin (0..14)...
  EXPECT_EQ(request_all(cache, keys), 1u);
  keys[0].rect = {0, 0, 14, 14};  // ...which holds this
  EXPECT_EQ(request_all(cache, keys), 0u);
}

// Level 2 (a texel a 4x4 block) is the depth pyramid's finest cells, each its nearest code
// and empty where no texel of the block is covered; level 3 is level 2 coarsened by the
// warp's rule. Over the whole map and over a part of it, from decoded maps and from the
// file's blocks.
void expect_coarse_levels_from_the_pyramid(lfr::lf::Codec codec) {
  const auto lf = lfr::testing::acquire_file(lfr::testing::sphere_mesh({0.0f, 0.0f, 0.0f}, 0.1f, 3),
                                             2, 64, codec);
  const auto prepared = lfr::lf::PreparedLightField::create(lf->file()).value();
  const lfr::lf::DepthPyramid& pyramid = prepared->pyramid();
  const std::uint32_t tolerance =
      static_cast<std::uint32_t>(prepared->geometry().tolerance / prepared->geometry().depth_scale);
  for (const std::uint16_t cam : {std::uint16_t{0}, std::uint16_t{77}}) {
    std::vector<std::uint16_t> level2(16 * 16);
    std::size_t covered = 0;
    for (std::uint32_t y = 0; y < 16; ++y) {
      for (std::uint32_t x = 0; x < 16; ++x) {
        const auto c = pyramid.cell(cam, 0, x, y);
        level2[y * 16 + x] = c.empty() ? lfr::lf::kDepthEmpty : static_cast<std::uint16_t>(c.min);
        covered += c.empty() ? 0u : 1u;
      }
    }
    ASSERT_GT(covered, 20u) << "the camera sees the sphere";
    std::vector<std::uint16_t> level3(8 * 8);
    WarpLevels::coarsen(level2, 16, level3, tolerance, {0, 0, 8, 8});
    for (const WarpLevels::Rect rect :
         {WarpLevels::Rect{0, 0, 16, 16}, WarpLevels::Rect{3, 5, 11, 9}}) {
      WarpDepthCache cache(*prepared, 1);
      cache.begin();
      ASSERT_TRUE(cache.request({cam, 2, rect}));
      ASSERT_TRUE(cache.request({cam, 3, {rect.x0 / 2, rect.y0 / 2, rect.x1 / 2, rect.y1 / 2}}));
      for (std::size_t i = 0; i < cache.fills(); ++i) {
        cache.fill(i, 0);
      }
      for (std::uint32_t y = rect.y0; y < rect.y1; ++y) {
        for (std::uint32_t x = rect.x0; x < rect.x1; ++x) {
          EXPECT_EQ(cache.map(0).depth[y * 16 + x], level2[y * 16 + x]) << x << "," << y;
        }
      }
      for (std::uint32_t y = rect.y0 / 2; y < rect.y1 / 2; ++y) {
        for (std::uint32_t x = rect.x0 / 2; x < rect.x1 / 2; ++x) {
          EXPECT_EQ(cache.map(1).depth[y * 8 + x], level3[y * 8 + x]) << x << "," << y;
        }
      }
    }
  }
}

TEST(WarpDepthCache, MakesLevelTwoFromThePyramidsCellsAndCoarserByTheRule) {
  expect_coarse_levels_from_the_pyramid(lfr::lf::Codec::raw);
  expect_coarse_levels_from_the_pyramid(lfr::lf::Codec::etc2_eac);
  if (lfr::lf::can_encode(lfr::lf::Codec::bc1_bc4)) {
    expect_coarse_levels_from_the_pyramid(lfr::lf::Codec::bc1_bc4);
  }
}

}  // namespace
