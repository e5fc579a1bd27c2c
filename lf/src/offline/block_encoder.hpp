#pragma once
// The block encoder behind encode_maps: libsquish where the build has it
// (block_encoder_squish.cpp), nothing otherwise (block_encoder_unavailable.cpp), so that
// lf_offline builds without libsquish and says so instead of failing to link.

#include <cstddef>
#include <cstdint>

#include "lfr/lf/storage/codec.hpp"

namespace lfr::lf {

[[nodiscard]] bool block_encoder_available() noexcept;

// One camera's raw maps (RGB8, uint16 depth codes) into `codec`'s blocks.
void encode_camera_blocks(Codec codec, std::uint32_t resolution, const std::byte* rgb,
                          const std::byte* depth, std::byte* colour_out, std::byte* depth_out);

}  // namespace lfr::lf
