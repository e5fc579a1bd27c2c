#pragma once
// What the SIFT's translation units share: the method's constants (Lowe's and OpenCV's
// values) and the row kernels, each with its vector path and scalar twin.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "lfr/recog/sift/sift.hpp"

namespace lfr::recog::detail {

inline constexpr int kBorder = 5;  // extrema closer to an octave's edge are ignored
inline constexpr int kMaxRefineSteps = 5;
inline constexpr int kOrientationBins = 36;
inline constexpr float kOrientationRadius = 3.0f * 1.5f;  // in units of the keypoint's scale
inline constexpr float kOrientationSigma = 1.5f;
inline constexpr float kPeakRatio = 0.8f;
inline constexpr int kDescriptorWidth = 4;          // 4 x 4 spatial bins
inline constexpr int kDescriptorBins = 8;           // orientations per spatial bin
inline constexpr float kDescriptorBinWidth = 3.0f;  // spatial bin, in units of the keypoint's scale
inline constexpr float kDescriptorClip = 0.2f;
inline constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;
inline constexpr int kMaxLevels = 8;
inline constexpr int kMaxRadius = 64;  // of the orientation and descriptor windows, in pixels
inline constexpr int kWindowRow = 2 * kMaxRadius + 1 + 8;

// Marks in `out` (one byte per pixel of [x0, x1)) the DoG samples of one row that are
// above `threshold` in magnitude and not below (not above) any of their 26 neighbours in
// the three planes: the candidate maxima (minima). `d` points at the row in the middle
// plane; `rows` is scratch for 6 * (x1 - x0 + 2) floats.
void extrema_row(const float* d, std::ptrdiff_t w, std::ptrdiff_t plane, int x0, int x1,
                 float threshold, bool simd, float* rows, std::uint8_t* out) noexcept;

// Solves the 3x3 system h x = b by Cramer's rule; false when h is singular.
bool solve3(const float h[3][3], const float b[3], float x[3]) noexcept;

// Gradient magnitude and direction ([0, 2pi), image coordinates) of pixels x0 .. x0+n-1
// of `row`, whose neighbours above and below lie w floats away.
void gradients(const float* row, std::ptrdiff_t w, int x0, int n, float* mag, float* ang,
               bool simd) noexcept;

}  // namespace lfr::recog::detail

namespace lfr::recog {

template <typename Body>
void Sift::parallel(std::size_t count, Body& body) noexcept {
  if (pool_ != nullptr) {
    pool_->run(count, body);
    return;
  }
  for (std::size_t i = 0; i < count; ++i) {
    body(i, std::size_t{0});
  }
}

// Below this many pixels an image's pass runs on the caller alone: waking the workers
// (some microseconds) costs more than they would save.
inline constexpr std::size_t kMinParallelPixels = std::size_t{1} << 15;

template <typename Body>
void Sift::parallel_rows(std::uint32_t rows, std::uint32_t width, Body&& body) noexcept {
  // A few bands per lane, so that lanes finishing early take another.
  const std::size_t lanes = lanes_.size();
  const std::uint32_t band =
      lanes == 1 || std::size_t{rows} * width < kMinParallelPixels
          ? rows
          : std::max<std::uint32_t>(
                8, (rows + 4 * std::uint32_t(lanes) - 1) / (4 * std::uint32_t(lanes)));
  const std::size_t bands = band == 0 ? 0 : (rows + band - 1) / band;
  auto task = [&](std::size_t i, std::size_t lane) {
    const auto y0 = static_cast<std::uint32_t>(i) * band;
    body(y0, std::min(rows, y0 + band), lanes_[lane]);
  };
  parallel(bands, task);
}

}  // namespace lfr::recog
