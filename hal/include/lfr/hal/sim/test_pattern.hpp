#pragma once
// A moving test pattern that carries its own frame index, so that a test at the far end of a
// transport can check every byte of a delivered image: the first 8 bytes hold the index
// (little-endian), every other byte is (x * bytes_per_pixel + c + 2 * y + index) mod 251.
// A misplaced or missing packet breaks the pattern; a prime modulus keeps rows from
// repeating one another.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "lfr/hal/core/frame.hpp"

namespace lfr::hal {

// Writes frame `index` of the pattern into `image` (height rows of width * bpp bytes).
void fill_test_pattern(std::span<std::byte> image, std::uint32_t width, std::uint32_t height,
                       PixelFormat format, std::uint64_t index) noexcept;

// The frame index if `image` is exactly a frame of the pattern, else nothing.
[[nodiscard]] std::optional<std::uint64_t> check_test_pattern(std::span<const std::byte> image,
                                                              std::uint32_t width,
                                                              std::uint32_t height,
                                                              PixelFormat format) noexcept;

}  // namespace lfr::hal
