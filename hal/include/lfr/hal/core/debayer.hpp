#pragma once
// Bayer RGGB (PixelFormat::bayer_rg8: red at even rows and columns) to RGB8 by bilinear
// interpolation: each missing colour is the mean of its nearest same-colour neighbours (two
// or four), rounded to nearest, with the image mirrored at its borders. The method of
// OpenCV's cvtColor(COLOR_BayerBG2RGB), which names the pattern by the second row and
// column, and which the tests use as the reference. Allocation-free.

#include <cstdint>
#include <span>

#include "lfr/hal/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

// bayer: height rows of `stride` bytes (>= width); rgb: width * height * 3 bytes. Width and
// height of at least 2 (one whole RGGB cell).
expected<void, Error> debayer_rggb(std::span<const std::uint8_t> bayer, std::uint32_t width,
                                   std::uint32_t height, std::size_t stride,
                                   std::span<std::uint8_t> rgb) noexcept;

}  // namespace lfr::hal
