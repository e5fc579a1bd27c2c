#include "codec_encoder.hpp"

#include <squish.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <thread>

namespace lfr::tools {
namespace {

// uint16 depth code -> n-bit code with the all-ones value for "empty".
unsigned narrow_depth(std::uint16_t code, unsigned max_code, unsigned empty) {
  if (code == lf::kDepthEmpty) {
    return empty;
  }
  return (unsigned{code} * max_code + lf::kDepthMaxCode / 2) / lf::kDepthMaxCode;
}

void encode_camera(lf::Codec codec, std::uint32_t r, const std::byte* rgb, const std::byte* depth,
                   std::byte* colour_out, std::byte* depth_out) {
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
    if (codec == lf::Codec::dxt3) {
      // DXT3 keeps alpha as 4 bits, a = round(alpha * 15 / 255): code c is stored exactly as 17c.
      rgba[t * 4 + 3] =
          static_cast<std::uint8_t>(17 * narrow_depth(code, lf::kDepth4MaxCode, lf::kDepth4Empty));
    } else {
      rgba[t * 4 + 3] = 255;
      // libsquish's BC4 encodes the red channel.
      depth_rgba[t * 4] =
          static_cast<std::uint8_t>(narrow_depth(code, lf::kDepth8MaxCode, lf::kDepth8Empty));
    }
  }
  const int w = static_cast<int>(r);
  if (codec == lf::Codec::dxt3) {
    squish::CompressImage(rgba.data(), w, w, colour_out, squish::kDxt3 | squish::kColourClusterFit);
  } else {
    squish::CompressImage(rgba.data(), w, w, colour_out, squish::kDxt1 | squish::kColourClusterFit);
    squish::CompressImage(depth_rgba.data(), w, w, depth_out, squish::kBc4);
  }
}

}  // namespace

EncodedMaps encode_maps(lf::Codec codec, std::uint32_t resolution, std::uint32_t cameras,
                        std::span<const std::byte> rgb, std::span<const std::byte> depth,
                        unsigned threads) {
  EncodedMaps out;
  if (codec == lf::Codec::raw) {
    out.colour.assign(rgb.begin(), rgb.end());
    out.depth.assign(depth.begin(), depth.end());
    return out;
  }
  const std::size_t raw_colour = lf::colour_map_bytes(lf::Codec::raw, resolution);
  const std::size_t raw_depth = lf::depth_map_bytes(lf::Codec::raw, resolution);
  const std::size_t colour_bytes = lf::colour_map_bytes(codec, resolution);
  const std::size_t depth_bytes = lf::depth_map_bytes(codec, resolution);
  out.colour.resize(colour_bytes * cameras);
  out.depth.resize(depth_bytes * cameras);
  std::atomic<std::uint32_t> next{0};
  auto worker = [&] {
    for (std::uint32_t cam = next++; cam < cameras; cam = next++) {
      encode_camera(codec, resolution, rgb.data() + cam * raw_colour,
                    depth.data() + cam * raw_depth, out.colour.data() + cam * colour_bytes,
                    out.depth.data() + cam * depth_bytes);
    }
  };
  const unsigned n = std::max(1u, threads == 0 ? std::thread::hardware_concurrency() : threads);
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < n; ++t) {
    pool.emplace_back(worker);
  }
  for (auto& t : pool) {
    t.join();
  }
  return out;
}

}  // namespace lfr::tools
