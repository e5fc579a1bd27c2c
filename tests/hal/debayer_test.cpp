// Debayering by known answers: flat colours stay flat, and each colour's own samples pass
// through unchanged. (OpenCV's demosaic is the reference in tests/tools/debayer_oracle_test.)
#include "lfr/hal/core/debayer.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

std::vector<std::uint8_t> mosaic(std::uint32_t w, std::uint32_t h, std::uint8_t r, std::uint8_t g,
                                 std::uint8_t b) {
  std::vector<std::uint8_t> m(std::size_t{w} * h);
  for (std::uint32_t y = 0; y < h; ++y) {
    for (std::uint32_t x = 0; x < w; ++x) {
      m[y * w + x] = (y % 2 == 0) ? (x % 2 == 0 ? r : g) : (x % 2 == 0 ? g : b);
    }
  }
  return m;
}

TEST(Debayer, AFlatColourStaysFlatEverywhereBordersIncluded) {
  const auto m = mosaic(10, 6, 200, 120, 30);
  std::vector<std::uint8_t> rgb(10 * 6 * 3);
  ASSERT_TRUE(lfr::hal::debayer_rggb(m, 10, 6, 10, rgb));
  for (std::size_t i = 0; i < 60; ++i) {
    EXPECT_EQ(rgb[i * 3 + 0], 200) << i;
    EXPECT_EQ(rgb[i * 3 + 1], 120) << i;
    EXPECT_EQ(rgb[i * 3 + 2], 30) << i;
  }
}

TEST(Debayer, SamplesKeepTheirValueAndNeighboursAverage) {
  std::vector<std::uint8_t> m(4 * 4, 0);
  m[1 * 4 + 1] = 100;  // a blue sample
  std::vector<std::uint8_t> rgb(4 * 4 * 3);
  ASSERT_TRUE(lfr::hal::debayer_rggb(m, 4, 4, 4, rgb));
  EXPECT_EQ(rgb[(1 * 4 + 1) * 3 + 2], 100);  // its own blue
  EXPECT_EQ(rgb[(1 * 4 + 2) * 3 + 2], 50);   // green beside it: (100 + 0) / 2
  EXPECT_EQ(rgb[(2 * 4 + 2) * 3 + 2], 25);   // red diagonal to it: 100 / 4
}

TEST(Debayer, StrideSkipsRowPadding) {
  const auto tight = mosaic(6, 4, 10, 20, 30);
  std::vector<std::uint8_t> padded(8 * 4, 255);
  for (std::uint32_t y = 0; y < 4; ++y) {
    std::copy_n(tight.begin() + y * 6, 6, padded.begin() + y * 8);
  }
  std::vector<std::uint8_t> a(6 * 4 * 3);
  std::vector<std::uint8_t> b(6 * 4 * 3);
  ASSERT_TRUE(lfr::hal::debayer_rggb(tight, 6, 4, 6, a));
  ASSERT_TRUE(lfr::hal::debayer_rggb(padded, 6, 4, 8, b));
  EXPECT_EQ(a, b);
}

TEST(Debayer, BadSizesAreRefused) {
  std::vector<std::uint8_t> m(16);
  std::vector<std::uint8_t> rgb(48);
  EXPECT_FALSE(lfr::hal::debayer_rggb(m, 1, 16, 1, std::span(rgb).first(48)));
  EXPECT_FALSE(lfr::hal::debayer_rggb(m, 4, 4, 3, rgb));
  EXPECT_FALSE(lfr::hal::debayer_rggb(m, 4, 4, 4, std::span(rgb).first(40)));
  EXPECT_FALSE(lfr::hal::debayer_rggb(std::span(m).first(10), 4, 4, 4, rgb));
}

}  // namespace
