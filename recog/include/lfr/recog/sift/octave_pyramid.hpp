#pragma once
// Octave low-pass pyramid (paper, section 3.1): each level is the previous one low-passed by
// the separable 5-tap binomial [1 4 6 4 1] / 16 (a close approximation of a Gaussian of
// sigma 1, which keeps aliasing below a few percent at 2x decimation) and then decimated by
// 2 in both directions (floor of the size; borders repeat the edge pixel). Level 0 is the
// input converted to float. Works on RGB8 (three channels, values 0..255) and on float grey
// images; every buffer is sized for the largest image at create(), so build() allocates
// nothing and a pyramid is reused frame after frame (the SIFT stage uses it too).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "lfr/platform/expected.hpp"
#include "lfr/recog/error.hpp"

namespace lfr::recog {

// One level: `channels` interleaved floats per pixel, rows `width * channels` apart.
struct PyramidLevel {
  const float* data = nullptr;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  int channels = 0;

  [[nodiscard]] const float* row(std::uint32_t y) const noexcept {
    return data + std::size_t{y} * width * static_cast<std::size_t>(channels);
  }
};

class OctavePyramid {
 public:
  static constexpr int kMaxLevels = 16;

  // Up to `levels` levels (1 .. kMaxLevels, level 0 included) of images up to
  // max_width x max_height with `channels` (1 or 3).
  static expected<OctavePyramid, Error> create(std::uint32_t max_width, std::uint32_t max_height,
                                               int levels, int channels);

  // Builds every level that is at least 1 x 1. `stride` is in bytes (RGB8) or floats (grey)
  // per row. The channel count must match create().
  expected<void, Error> build_rgb8(const std::uint8_t* rgb, std::uint32_t width,
                                   std::uint32_t height, std::size_t stride) noexcept;
  expected<void, Error> build_grey(const float* grey, std::uint32_t width, std::uint32_t height,
                                   std::size_t stride) noexcept;

  [[nodiscard]] int levels() const noexcept { return built_; }
  [[nodiscard]] PyramidLevel level(int i) const noexcept;

 private:
  OctavePyramid(std::uint32_t max_width, std::uint32_t max_height, int levels, int channels);
  expected<void, Error> check(std::uint32_t width, std::uint32_t height, std::size_t stride,
                              std::size_t min_stride) const noexcept;
  void reduce(int from) noexcept;

  std::uint32_t max_width_;
  std::uint32_t max_height_;
  int max_levels_;
  int channels_;
  int built_ = 0;
  std::uint32_t widths_[kMaxLevels] = {};
  std::uint32_t heights_[kMaxLevels] = {};
  std::size_t offsets_[kMaxLevels] = {};
  std::vector<float> storage_;
  std::vector<float> scratch_;  // the horizontal pass of one reduction
};

}  // namespace lfr::recog
