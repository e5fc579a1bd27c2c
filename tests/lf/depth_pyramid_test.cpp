#include "lfr/lf/render/depth_pyramid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <vector>

#include "lfr/lf/storage/codec.hpp"

namespace {

using lfr::lf::DepthPyramid;

// Maps of blobs of object on an empty background, at a size that is not a power of two.
std::vector<std::uint16_t> blob_maps(std::uint32_t res, std::uint32_t maps, std::mt19937& rng) {
  std::vector<std::uint16_t> depth(std::size_t{res} * res * maps, lfr::lf::kDepthEmpty);
  std::uniform_int_distribution<int> code(0, lfr::lf::kDepthMaxCode);
  std::uniform_real_distribution<float> where(0.0f, float(res));
  for (std::uint32_t m = 0; m < maps; ++m) {
    for (int b = 0; b < 4; ++b) {
      const float cx = where(rng);
      const float cy = where(rng);
      const float radius = where(rng) / 4.0f;
      for (std::uint32_t y = 0; y < res; ++y) {
        for (std::uint32_t x = 0; x < res; ++x) {
          if ((float(x) - cx) * (float(x) - cx) + (float(y) - cy) * (float(y) - cy) <
              radius * radius) {
            depth[(m * res + y) * res + x] = static_cast<std::uint16_t>(code(rng));
          }
        }
      }
    }
  }
  return depth;
}

TEST(DepthPyramid, BoundsHoldEveryObjectCodeOfTheRectangle) {
  std::mt19937 rng(7);
  constexpr std::uint32_t res = 100;
  constexpr std::uint32_t maps = 3;
  const auto depth = blob_maps(res, maps, rng);
  const auto pyramid = DepthPyramid::create(depth, res, maps).value();
  std::uniform_int_distribution<int> coord(-20, int(res) + 20);
  std::uniform_int_distribution<int> size(0, 40);
  std::uniform_int_distribution<std::uint32_t> map(0, maps - 1);
  int non_empty = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const std::uint32_t m = map(rng);
    const int x0 = coord(rng);
    const int y0 = coord(rng);
    const int x1 = x0 + (trial % 7 == 0 ? 3 * size(rng) : size(rng));
    const int y1 = y0 + size(rng);
    std::uint16_t lo = 0xFFFF;
    std::uint16_t hi = 0;
    for (int y = std::max(y0, 0); y <= std::min(y1, int(res) - 1); ++y) {
      for (int x = std::max(x0, 0); x <= std::min(x1, int(res) - 1); ++x) {
        const std::uint16_t c = depth[(m * res + std::uint32_t(y)) * res + std::uint32_t(x)];
        if (c != lfr::lf::kDepthEmpty) {
          lo = std::min(lo, c);
          hi = std::max(hi, c);
        }
      }
    }
    const auto r = pyramid.bounds(m, x0, y0, x1, y1);
    if (lo <= hi) {
      ++non_empty;
      ASSERT_FALSE(r.empty()) << trial;
      ASSERT_LE(r.min, lo) << trial;
      ASSERT_GE(r.max, hi) << trial;
    }
  }
  EXPECT_GT(non_empty, 5000);
}

// Every cell of every level is the exact range of its texels: codes at the edges of the
// unsigned range and across the sign bit (the vector path compares them signed, flipped), at
// a width whose last columns take the scalar path.
TEST(DepthPyramid, EveryCellIsExactlyItsTexelsRange) {
  std::mt19937 rng(3);
  constexpr std::uint32_t res = 100;
  const std::array<std::uint16_t, 7> edges{
      0, 1, 0x7FFF, 0x8000, 0x8001, lfr::lf::kDepthMaxCode, lfr::lf::kDepthEmpty};
  std::vector<std::uint16_t> depth(std::size_t{res} * res * 2);
  std::uniform_int_distribution<std::size_t> pick(0, edges.size() - 1);
  std::uniform_int_distribution<int> any(0, 0xFFFF);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    depth[i] = i % 3 == 0 ? static_cast<std::uint16_t>(any(rng)) : edges[pick(rng)];
  }
  const auto pyramid = DepthPyramid::create(depth, res, 2).value();
  for (std::uint32_t m = 0; m < 2; ++m) {
    for (std::size_t level = 0; level < pyramid.level_count(); ++level) {
      const std::uint32_t side = 1u << (DepthPyramid::kFirstLevel + level);
      for (std::uint32_t cy = 0; cy < pyramid.level_cells(level); ++cy) {
        for (std::uint32_t cx = 0; cx < pyramid.level_cells(level); ++cx) {
          std::uint16_t lo = 0xFFFF;
          std::uint16_t hi = 0;
          for (std::uint32_t y = cy * side; y < std::min((cy + 1) * side, res); ++y) {
            for (std::uint32_t x = cx * side; x < std::min((cx + 1) * side, res); ++x) {
              const std::uint16_t c = depth[(m * res + y) * res + x];
              if (c != lfr::lf::kDepthEmpty) {
                lo = std::min(lo, c);
                hi = std::max(hi, c);
              }
            }
          }
          const auto r = pyramid.cell(m, level, cx, cy);
          ASSERT_EQ(r.min, lo) << m << " level " << level << " cell " << cx << "," << cy;
          ASSERT_EQ(r.max, hi) << m << " level " << level << " cell " << cx << "," << cy;
        }
      }
    }
  }
}

TEST(DepthPyramid, EmptyWhereNothingIsAndExactOnOneCell) {
  constexpr std::uint32_t res = 64;
  std::vector<std::uint16_t> depth(res * res, lfr::lf::kDepthEmpty);
  depth[10 * res + 9] = 500;  // cell (2, 2) of the 4x4 level
  depth[11 * res + 10] = 700;
  const auto pyramid = DepthPyramid::create(depth, res, 1).value();
  EXPECT_TRUE(pyramid.bounds(0, 0, 0, 7, 7).empty());
  EXPECT_TRUE(pyramid.bounds(0, 64, 64, 80, 80).empty()) << "outside the map";
  EXPECT_TRUE(pyramid.bounds(0, -9, -9, -1, -1).empty());
  const auto cell = pyramid.bounds(0, 8, 8, 11, 11);
  EXPECT_EQ(cell.min, 500);
  EXPECT_EQ(cell.max, 700);
  const auto whole = pyramid.bounds(0, -5, -5, 100, 100);
  EXPECT_EQ(whole.min, 500);
  EXPECT_EQ(whole.max, 700);
}

TEST(DepthPyramid, RefusesMapsOfTheWrongSize) {
  const std::vector<std::uint16_t> depth(100);
  EXPECT_FALSE(DepthPyramid::create(depth, 10, 2));
  EXPECT_FALSE(DepthPyramid::create(depth, 0, 1));
  EXPECT_TRUE(DepthPyramid::create(depth, 10, 1));
}

}  // namespace
