#pragma once
// The improved pre-stage's feature: a joint 8 x 8 x 8 RGB histogram of the object's pixels
// (the background, near black in COIL-100 and masked out by depth on the vehicle, is left
// out), normalised to sum 1 and stored as square roots, so that the dot product of two
// histograms is their Bhattacharyya coefficient (1 for equal colour distributions, 0 for
// disjoint ones). Kept sparse too: an object fills few of the 512 bins, and matching only
// visits those. Each pixel votes into the 2 x 2 x 2 bins around its colour with trilinear
// weights (soft binning), so that colours near a bin edge do not flip bins between
// neighbouring views. Every third pixel of every third row is counted: at 128 x 128 that is
// 1849 pixels, enough for a stable histogram (measured: the same top-k recall on COIL-100 as
// every second pixel) in about 12 microseconds.

#include <array>
#include <cstddef>
#include <cstdint>

#include "lfr/platform/expected.hpp"
#include "lfr/recog/error.hpp"

namespace lfr::recog {

struct ColourHistogram {
  static constexpr int kBinsPerChannel = 8;
  static constexpr int kBins = kBinsPerChannel * kBinsPerChannel * kBinsPerChannel;
  // A pixel whose R + G + B is below this is background.
  static constexpr int kBackgroundSum = 48;
  // Pixels counted: every kStep-th of every kStep-th row.
  static constexpr std::uint32_t kStep = 3;

  std::array<float, kBins> root{};          // sqrt of the normalised counts
  std::array<std::uint16_t, kBins> used{};  // indices of the non-zero bins, ascending
  std::uint16_t used_count = 0;
  std::uint32_t pixels = 0;  // object pixels counted

  // From an RGB8 image (`stride` bytes per row). Refuses an empty image.
  static expected<ColourHistogram, Error> compute(const std::uint8_t* rgb, std::uint32_t width,
                                                  std::uint32_t height,
                                                  std::size_t stride) noexcept;
  // Bhattacharyya coefficient with another histogram.
  [[nodiscard]] float similarity(const ColourHistogram& other) const noexcept;
};

}  // namespace lfr::recog
