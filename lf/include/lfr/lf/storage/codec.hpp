#pragma once
// How a light field's parabolic maps are stored. Sizes are fixed by codec and resolution,
// so a file's section lengths can be checked before anything is read.
//
//   raw      colour RGB8 (3 bytes/texel) + depth uint16 (2 bytes/texel): 5 bytes/texel
//   dxt3     the paper's choice: one DXT3 (BC2) texture per camera, colour in the colour
//            block, depth in the 4-bit explicit alpha: 1 byte/texel, depth in 15 steps
//   bc1_bc4  BC1 colour (0.5 byte/texel) + BC4 depth (0.5 byte/texel, 8-bit endpoints with
//            interpolation): 1 byte/texel; both sampled natively by desktop and NVIDIA GPUs
//   etc2_eac ETC2 RGB8 punch-through-alpha colour (0.5 byte/texel; its 1-bit alpha is the
//            coverage: transparent texels are empty) + EAC R11 depth (0.5 byte/texel, 11-bit,
//            the object's texels only): 1 byte/texel; formats every OpenGL ES 3.0 driver
//            samples natively (Mali, Adreno, ...)
// Block codecs store 4x4 texel blocks row by row; resolutions are multiples of 4.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "lfr/platform/named_enum.hpp"

namespace lfr::lf {

// The numbers are the light-field file's codec field: only ever append.
#define LFR_LF_CODECS(X)                                             \
  X(raw, "uncompressed: RGB8 colour, uint16 depth")                  \
  X(dxt3, "DXT3 blocks: colour and 4-bit depth in their alpha")      \
  X(bc1_bc4, "BC1 colour blocks and BC4 depth blocks (8-bit depth)") \
  X(etc2_eac, "ETC2 colour blocks (coverage in their 1-bit alpha) and EAC R11 depth blocks")
LFR_DECLARE_NAMED_ENUM(Codec, std::uint32_t, LFR_LF_CODECS);

// Bytes of one camera's colour / depth map at `resolution` x `resolution` (dxt3 keeps depth
// inside the colour blocks: its depth maps take 0 bytes).
[[nodiscard]] std::uint64_t colour_map_bytes(Codec c, std::uint32_t resolution) noexcept;
[[nodiscard]] std::uint64_t depth_map_bytes(Codec c, std::uint32_t resolution) noexcept;

// Depth is stored as uint16 over [near, far] of the light field; this value means "the ray
// from the camera through this texel misses the object".
inline constexpr std::uint16_t kDepthEmpty = 0xFFFF;
inline constexpr std::uint16_t kDepthMaxCode = 0xFFFE;
// The block codecs' depth codes: 0 .. max over [near, far], all bits set = empty.
inline constexpr std::uint8_t kDepth8Empty = 0xFF;
inline constexpr std::uint8_t kDepth8MaxCode = 0xFE;
inline constexpr std::uint8_t kDepth4Empty = 0x0F;
inline constexpr std::uint8_t kDepth4MaxCode = 0x0E;
// EAC R11 holds the object's depth in 0 .. 2047 (coverage comes from the colour's alpha).
inline constexpr std::uint16_t kDepth11MaxCode = 0x7FF;

// Decoding one camera's maps to raw (RGB8 + uint16 depth codes), for renderers that cannot
// sample the codec natively: done once at load, never per frame. An empty `rgb_out` decodes
// the depth alone (for a renderer that samples the colour blocks itself).
void decode_maps(Codec c, std::uint32_t resolution, std::span<const std::byte> colour,
                 std::span<const std::byte> depth, std::span<std::uint8_t> rgb_out,
                 std::span<std::uint16_t> depth_out) noexcept;

// decode_maps()'s depth codes of block `block` (row-major, 16 texels) of a block codec's
// (not raw's) maps: for a renderer that decodes a part of a camera's depth as it renders.
void decode_depth_block(Codec c, std::span<const std::byte> colour,
                        std::span<const std::byte> depth, std::size_t block,
                        std::uint16_t out[16]) noexcept;

// Block decoders (public for tests): 16 texels, row-major, of one 4x4 block.
void decode_bc1_block(const std::byte* block, std::uint8_t rgb[16][3]) noexcept;
void decode_bc4_block(const std::byte* block, std::uint8_t values[16]) noexcept;
void decode_dxt3_alpha(const std::byte* block, std::uint8_t alpha4[16]) noexcept;
// ETC2 RGB8 with punch-through alpha: `opaque` false for the transparent texels (black).
void decode_etc2_a1_block(const std::byte* block, std::uint8_t rgb[16][3],
                          bool opaque[16]) noexcept;
void decode_eac_r11_block(const std::byte* block, std::uint16_t values[16]) noexcept;  // 0..2047

}  // namespace lfr::lf
