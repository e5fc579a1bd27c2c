#include "lfr/hal/sim/test_pattern.hpp"

namespace lfr::hal {
namespace {

constexpr std::size_t kIndexBytes = 8;
constexpr std::uint64_t kModulus = 251;

std::byte pattern_byte(std::size_t column_byte, std::uint32_t y, std::uint64_t index) noexcept {
  return static_cast<std::byte>((column_byte + 2 * std::uint64_t{y} + index) % kModulus);
}

}  // namespace

void fill_test_pattern(std::span<std::byte> image, std::uint32_t width, std::uint32_t height,
                       PixelFormat format, std::uint64_t index) noexcept {
  const std::size_t row = std::size_t{width} * bytes_per_pixel(format);
  if (row == 0 || image.size() < row * height) {
    return;
  }
  for (std::uint32_t y = 0; y < height; ++y) {
    std::byte* p = image.data() + y * row;
    for (std::size_t i = 0; i < row; ++i) {
      p[i] = pattern_byte(i, y, index);
    }
  }
  for (std::size_t i = 0; i < kIndexBytes && i < image.size(); ++i) {
    image[i] = static_cast<std::byte>(index >> (8 * i));
  }
}

std::optional<std::uint64_t> check_test_pattern(std::span<const std::byte> image,
                                                std::uint32_t width, std::uint32_t height,
                                                PixelFormat format) noexcept {
  const std::size_t row = std::size_t{width} * bytes_per_pixel(format);
  if (row == 0 || image.size() < row * height || row * height < kIndexBytes) {
    return std::nullopt;
  }
  std::uint64_t index = 0;
  for (std::size_t i = 0; i < kIndexBytes; ++i) {
    index |= std::uint64_t{std::to_integer<std::uint8_t>(image[i])} << (8 * i);
  }
  for (std::uint32_t y = 0; y < height; ++y) {
    const std::byte* p = image.data() + y * row;
    for (std::size_t i = 0; i < row; ++i) {
      if (y * row + i >= kIndexBytes && p[i] != pattern_byte(i, y, index)) {
        return std::nullopt;
      }
    }
  }
  return index;
}

}  // namespace lfr::hal
