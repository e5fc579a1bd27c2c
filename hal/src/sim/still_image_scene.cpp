#include "lfr/hal/sim/still_image_scene.hpp"

#include <algorithm>

namespace lfr::hal {

expected<StillImageScene, Error> StillImageScene::create(std::span<const std::uint8_t> rgb,
                                                         std::uint32_t width,
                                                         std::uint32_t height) {
  if (width == 0 || height == 0 || rgb.size() != std::size_t{width} * height * 3) {
    return unexpected(Error::invalid_configuration);
  }
  StillImageScene s;
  s.rgb_.assign(rgb.begin(), rgb.end());
  s.width_ = width;
  s.height_ = height;
  return s;
}

void StillImageScene::fill(void* context, std::uint64_t /*index*/, std::span<std::byte> image,
                           std::uint32_t width, std::uint32_t height, PixelFormat format) {
  static_cast<const StillImageScene*>(context)->draw(image, width, height, format);
}

void StillImageScene::draw(std::span<std::byte> image, std::uint32_t width, std::uint32_t height,
                           PixelFormat format) const noexcept {
  const std::size_t bpp = bytes_per_pixel(format);
  if (bpp == 0 || image.size() < std::size_t{width} * height * bpp) {
    return;
  }
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      std::uint8_t r = 0;
      std::uint8_t g = 0;
      std::uint8_t b = 0;
      if (x < width_ && y < height_) {  // outside the picture: black
        const std::uint8_t* p = rgb_.data() + (std::size_t{y} * width_ + x) * 3;
        r = p[0];
        g = p[1];
        b = p[2];
      }
      const auto luma = static_cast<std::uint32_t>((299 * r + 587 * g + 114 * b + 500) / 1000);
      std::byte* out = image.data() + (std::size_t{y} * width + x) * bpp;
      switch (format) {
        case PixelFormat::mono8:
          out[0] = static_cast<std::byte>(luma);
          break;
        case PixelFormat::mono16: {  // little-endian, full scale
          const std::uint32_t v = luma * 257;
          out[0] = static_cast<std::byte>(v & 0xffU);
          out[1] = static_cast<std::byte>(v >> 8);
          break;
        }
        case PixelFormat::rgb8:
          out[0] = static_cast<std::byte>(r);
          out[1] = static_cast<std::byte>(g);
          out[2] = static_cast<std::byte>(b);
          break;
        case PixelFormat::bgr8:
          out[0] = static_cast<std::byte>(b);
          out[1] = static_cast<std::byte>(g);
          out[2] = static_cast<std::byte>(r);
          break;
        case PixelFormat::bayer_rg8: {  // RGGB: red at even rows and columns
          const bool even_row = (y & 1U) == 0;
          const bool even_column = (x & 1U) == 0;
          out[0] = static_cast<std::byte>(even_row == even_column ? (even_row ? r : b) : g);
          break;
        }
        default:
          std::fill_n(out, bpp, std::byte{0});  // not a camera image format
          break;
      }
    }
  }
}

}  // namespace lfr::hal
