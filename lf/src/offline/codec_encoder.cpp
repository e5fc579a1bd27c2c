#include "lfr/lf/offline/codec_encoder.hpp"

#include <functional>

#include "offline/block_encoder.hpp"
#include "offline/camera_workers.hpp"

namespace lfr::lf {
namespace {

expected<void, Error> check_raw_maps(std::uint32_t resolution, std::uint32_t cameras,
                                     std::span<const std::byte> rgb,
                                     std::span<const std::byte> depth) {
  if (resolution == 0 || resolution % 4 != 0 || cameras == 0 ||
      rgb.size() != colour_map_bytes(Codec::raw, resolution) * cameras ||
      depth.size() != depth_map_bytes(Codec::raw, resolution) * cameras) {
    return unexpected(Error::invalid_argument);
  }
  return {};
}

}  // namespace

bool can_encode(Codec codec) noexcept {
  return codec == Codec::raw || codec == Codec::etc2_eac || block_encoder_available();
}

expected<EncodedMaps, Error> encode_maps(
    Codec codec, std::uint32_t resolution, std::uint32_t cameras, std::span<const std::byte> rgb,
    std::span<const std::byte> depth, unsigned threads,
    const std::function<void(std::uint32_t done, std::uint32_t total)>& progress) {
  if (auto fits = check_raw_maps(resolution, cameras, rgb, depth); !fits) {
    return unexpected(fits.error());
  }
  EncodedMaps out;
  if (codec == Codec::raw) {
    out.colour.assign(rgb.begin(), rgb.end());
    out.depth.assign(depth.begin(), depth.end());
    if (progress) {
      progress(cameras, cameras);
    }
    return out;
  }
  if (!can_encode(codec)) {
    return unexpected(Error::unsupported_codec);
  }
  const std::size_t raw_colour = colour_map_bytes(Codec::raw, resolution);
  const std::size_t raw_depth = depth_map_bytes(Codec::raw, resolution);
  const std::size_t colour_bytes = colour_map_bytes(codec, resolution);
  const std::size_t depth_bytes = depth_map_bytes(codec, resolution);
  out.colour.resize(colour_bytes * cameras);
  out.depth.resize(depth_bytes * cameras);
  detail::for_each_camera(
      cameras, threads,
      [&](std::uint32_t cam) {
        const std::byte* cam_rgb = rgb.data() + cam * raw_colour;
        const std::byte* cam_depth = depth.data() + cam * raw_depth;
        std::byte* colour_out = out.colour.data() + cam * colour_bytes;
        std::byte* depth_out = out.depth.data() + cam * depth_bytes;
        if (codec == Codec::etc2_eac) {
          encode_camera_etc(resolution, cam_rgb, cam_depth, colour_out, depth_out);
        } else {
          encode_camera_blocks(codec, resolution, cam_rgb, cam_depth, colour_out, depth_out);
        }
      },
      progress);
  return out;
}

}  // namespace lfr::lf
