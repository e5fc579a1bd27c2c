#include "lfr/hal/core/debayer.hpp"

namespace lfr::hal {
namespace {

// Mirrored index (reflect-101): -1 -> 1, n -> n - 2.
std::uint32_t mirror(std::int64_t i, std::uint32_t n) noexcept {
  if (i < 0) {
    return static_cast<std::uint32_t>(-i);
  }
  if (i >= n) {
    return static_cast<std::uint32_t>(2 * std::int64_t{n} - 2 - i);
  }
  return static_cast<std::uint32_t>(i);
}

}  // namespace

expected<void, Error> debayer_rggb(std::span<const std::uint8_t> bayer, std::uint32_t width,
                                   std::uint32_t height, std::size_t stride,
                                   std::span<std::uint8_t> rgb) noexcept {
  if (width < 2 || height < 2 || stride < width || bayer.size() < stride * (height - 1) + width ||
      rgb.size() != std::size_t{width} * height * 3) {
    return unexpected(Error::invalid_configuration);
  }
  const auto at = [&](std::int64_t x, std::int64_t y) -> unsigned {
    return bayer[std::size_t{mirror(y, height)} * stride + mirror(x, width)];
  };
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      const std::int64_t X = x;
      const std::int64_t Y = y;
      const unsigned own = at(X, Y);
      const unsigned cross = at(X - 1, Y) + at(X + 1, Y) + at(X, Y - 1) + at(X, Y + 1);
      const unsigned diagonal =
          at(X - 1, Y - 1) + at(X + 1, Y - 1) + at(X - 1, Y + 1) + at(X + 1, Y + 1);
      const unsigned across = at(X - 1, Y) + at(X + 1, Y);  // left and right
      const unsigned along = at(X, Y - 1) + at(X, Y + 1);   // above and below
      unsigned r = 0;
      unsigned g = 0;
      unsigned b = 0;
      const bool even_row = (y & 1U) == 0;
      const bool even_column = (x & 1U) == 0;
      if (even_row && even_column) {  // red
        r = own;
        g = (cross + 2) / 4;
        b = (diagonal + 2) / 4;
      } else if (!even_row && !even_column) {  // blue
        b = own;
        g = (cross + 2) / 4;
        r = (diagonal + 2) / 4;
      } else if (even_row) {  // green between reds (left, right) and blues (above, below)
        g = own;
        r = (across + 1) / 2;
        b = (along + 1) / 2;
      } else {  // green between blues (left, right) and reds (above, below)
        g = own;
        b = (across + 1) / 2;
        r = (along + 1) / 2;
      }
      std::uint8_t* p = rgb.data() + (std::size_t{y} * width + x) * 3;
      p[0] = static_cast<std::uint8_t>(r);
      p[1] = static_cast<std::uint8_t>(g);
      p[2] = static_cast<std::uint8_t>(b);
    }
  }
  return {};
}

}  // namespace lfr::hal
