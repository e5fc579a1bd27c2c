// Built without libsquish: encode_maps refuses the block codecs before it would get here.
#include "lfr/platform/panic.hpp"
#include "offline/block_encoder.hpp"

namespace lfr::lf {

bool block_encoder_available() noexcept {
  return false;
}

void encode_camera_blocks(Codec, std::uint32_t, const std::byte*, const std::byte*, std::byte*,
                          std::byte*) {
  LFR_ASSERT(false, "encode_maps checks block_encoder_available() first");
}

}  // namespace lfr::lf
