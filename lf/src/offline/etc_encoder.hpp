#pragma once
// lfr's own ETC2 (RGB8, punch-through alpha) and EAC R11 block encoders (Debian has none), for
// the etc2_eac codec.
// Offline: they search each block's modes, tables and base colours, which costs far more
// than decoding and is done once when a light field is acquired.

#include <cstddef>
#include <cstdint>

namespace lfr::lf {

// One 4x4 block of RGB8 texels, row-major, into ETC2 RGB8 with punch-through alpha: the
// texels with `used` set opaque and as close as its modes (differential, planar, T and H) allow,
// the others (the background the depth map marks empty) transparent.
void encode_etc2_block(const std::uint8_t rgb[16][3], const bool used[16], std::byte out[8]);

// One 4x4 block of 11-bit values (0..2047), row-major, into EAC R11, as close as the block's
// base, multiplier and table allow for the texels with `used` set (the others are free: the
// colour block says they are empty).
void encode_eac_r11_block(const std::uint16_t values[16], const bool used[16], std::byte out[8]);

}  // namespace lfr::lf
