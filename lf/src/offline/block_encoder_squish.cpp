#include <squish.h>

#include <cstring>
#include <vector>

#include "offline/block_encoder.hpp"

namespace lfr::lf {

bool block_encoder_available() noexcept {
  return true;
}

void encode_camera_blocks(Codec codec, std::uint32_t r, const std::byte* rgb,
                          const std::byte* depth, std::byte* colour_out, std::byte* depth_out) {
  const std::size_t texels = std::size_t{r} * r;
  std::vector<std::uint8_t> rgba(texels * 4);
  std::vector<std::uint8_t> depth_rgba(texels * 4, 0);
  for (std::size_t t = 0; t < texels; ++t) {
    std::uint16_t code = 0;
    std::memcpy(&code, depth + t * 2, 2);
    for (int k = 0; k < 3; ++k) {
      rgba[t * 4 + static_cast<std::size_t>(k)] =
          static_cast<std::uint8_t>(rgb[t * 3 + static_cast<std::size_t>(k)]);
    }
    if (codec == Codec::dxt3) {
      // DXT3 keeps alpha as 4 bits, a = round(alpha * 15 / 255): code c is stored exactly as 17c.
      rgba[t * 4 + 3] =
          static_cast<std::uint8_t>(17 * narrow_depth(code, kDepth4MaxCode, kDepth4Empty));
    } else {
      rgba[t * 4 + 3] = 255;
      // libsquish's BC4 encodes the red channel.
      depth_rgba[t * 4] =
          static_cast<std::uint8_t>(narrow_depth(code, kDepth8MaxCode, kDepth8Empty));
    }
  }
  const int w = static_cast<int>(r);
  if (codec == Codec::dxt3) {
    squish::CompressImage(rgba.data(), w, w, colour_out, squish::kDxt3 | squish::kColourClusterFit);
  } else {
    squish::CompressImage(rgba.data(), w, w, colour_out, squish::kDxt1 | squish::kColourClusterFit);
    squish::CompressImage(depth_rgba.data(), w, w, depth_out, squish::kBc4);
  }
}

}  // namespace lfr::lf
