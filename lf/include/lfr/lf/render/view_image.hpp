#pragma once
// An owning view image: colour, depth and mask of `pixels` pixels, with the ViewBuffers a
// renderer writes into. For tools and tests, and for a caller that sizes its images at init
// (it allocates in its constructor only).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "lfr/lf/geometry/view.hpp"

namespace lfr::lf {

struct ViewImage {
  std::vector<std::uint8_t> rgb;   // RGB8, row-major
  std::vector<float> depth;        // camera-frame z in metres, 0 where nothing was rendered
  std::vector<std::uint8_t> mask;  // 255 where the object covers the pixel
  explicit ViewImage(std::size_t pixels) : rgb(pixels * 3), depth(pixels), mask(pixels) {}
  [[nodiscard]] ViewBuffers buffers() noexcept { return {rgb, depth, mask}; }
};

}  // namespace lfr::lf
