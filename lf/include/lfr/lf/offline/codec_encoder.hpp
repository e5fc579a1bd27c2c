#pragma once
// Encoding raw light-field maps into the block codecs (offline: the S3TC codecs with
// libsquish, etc2_eac with lfr's own search). Decoding is in lf (storage/codec.hpp), without
// libsquish, so the runtime does not depend on it.

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "lfr/lf/error.hpp"
#include "lfr/lf/storage/codec.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::lf {

struct EncodedMaps {
  std::vector<std::byte> colour;
  std::vector<std::byte> depth;
};

// Whether this build encodes `codec`: raw and etc2_eac (lfr's own encoder) always, the S3TC
// codecs where it has libsquish (the cross-compiled builds may not).
[[nodiscard]] bool can_encode(Codec codec) noexcept;

// All cameras' maps, camera-major: `rgb` RGB8 and `depth` uint16 codes as acquired (raw).
// Fails with unsupported_codec for an S3TC codec in a build without libsquish, and with
// invalid_argument when the spans do not hold `cameras` raw maps of `resolution`.
// `threads` 0 = one per core. `progress` (if set) is called on the calling thread as cameras
// are done (etc2_eac's search takes seconds a hundred cameras).
[[nodiscard]] expected<EncodedMaps, Error> encode_maps(
    Codec codec, std::uint32_t resolution, std::uint32_t cameras, std::span<const std::byte> rgb,
    std::span<const std::byte> depth, unsigned threads,
    const std::function<void(std::uint32_t done, std::uint32_t total)>& progress = {});

}  // namespace lfr::lf
