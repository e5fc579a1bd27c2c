#pragma once
// The block encoders behind encode_maps: the S3TC codecs' through libsquish where the build
// has it (block_encoder_squish.cpp), nothing otherwise (block_encoder_unavailable.cpp), so
// that lf_offline builds without libsquish and says so instead of failing to link; etc2_eac's
// always (etc_encoder.cpp).

#include <cstddef>
#include <cstdint>

#include "lfr/lf/storage/codec.hpp"

namespace lfr::lf {

[[nodiscard]] bool block_encoder_available() noexcept;

// uint16 depth code -> n-bit code with `empty` (all ones) for "empty", to the nearest.
[[nodiscard]] inline unsigned narrow_depth(std::uint16_t code, unsigned max_code,
                                           unsigned empty) noexcept {
  if (code == kDepthEmpty) {
    return empty;
  }
  return (unsigned{code} * max_code + kDepthMaxCode / 2) / kDepthMaxCode;
}

// One camera's raw maps into etc2_eac's blocks: lfr's own encoders (offline/etc_encoder.hpp),
// in every build.
void encode_camera_etc(std::uint32_t resolution, const std::byte* rgb, const std::byte* depth,
                       std::byte* colour_out, std::byte* depth_out);

// One camera's raw maps (RGB8, uint16 depth codes) into `codec`'s blocks.
void encode_camera_blocks(Codec codec, std::uint32_t resolution, const std::byte* rgb,
                          const std::byte* depth, std::byte* colour_out, std::byte* depth_out);

}  // namespace lfr::lf
