#pragma once
// Encoding raw light-field maps into the block codecs (offline, with libsquish). Decoding
// is in lf (codec.hpp), without libsquish, so the runtime does not depend on it.

#include <cstdint>
#include <span>
#include <vector>

#include "lfr/lf/codec.hpp"

namespace lfr::tools {

struct EncodedMaps {
  std::vector<std::byte> colour;
  std::vector<std::byte> depth;
};

// All cameras' maps, camera-major: `rgb` RGB8 and `depth` uint16 codes as acquired (raw).
[[nodiscard]] EncodedMaps encode_maps(lf::Codec codec, std::uint32_t resolution,
                                      std::uint32_t cameras, std::span<const std::byte> rgb,
                                      std::span<const std::byte> depth, unsigned threads);

}  // namespace lfr::tools
