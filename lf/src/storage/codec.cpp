#include "lfr/lf/storage/codec.hpp"

#include <array>
#include <cstring>

#include "lfr/lf/storage/block_texels.hpp"
#include "lfr/lf/storage/etc_texels.hpp"
#include "lfr/platform/byte_order.hpp"

namespace lfr::lf {
namespace {

// Widens an n-bit depth code (n = 4 or 8) to the uint16 scale; the empty code stays empty.
std::uint16_t widen_depth(unsigned code, unsigned empty, unsigned max_code) {
  if (code == empty) {
    return kDepthEmpty;
  }
  return static_cast<std::uint16_t>((code * kDepthMaxCode + max_code / 2) / max_code);
}

}  // namespace

LFR_DEFINE_NAMED_ENUM(Codec, LFR_LF_CODECS)

std::uint64_t colour_map_bytes(Codec c, std::uint32_t resolution) noexcept {
  const std::uint64_t texels = std::uint64_t{resolution} * resolution;
  switch (c) {
    case Codec::raw:
      return texels * 3;
    case Codec::dxt3:
      return texels;  // 16 bytes per 16 texels
    case Codec::bc1_bc4:
    case Codec::etc2_eac:
      return texels / 2;  // 8 bytes per 16 texels
  }
  return 0;
}

std::uint64_t depth_map_bytes(Codec c, std::uint32_t resolution) noexcept {
  const std::uint64_t texels = std::uint64_t{resolution} * resolution;
  switch (c) {
    case Codec::raw:
      return texels * 2;
    case Codec::dxt3:
      return 0;
    case Codec::bc1_bc4:
    case Codec::etc2_eac:
      return texels / 2;
  }
  return 0;
}

void decode_bc1_block(const std::byte* block, std::uint8_t rgb[16][3]) noexcept {
  const std::uint16_t c0 = get_le16(block);
  const std::uint16_t c1 = get_le16(block + 2);
  std::array<std::array<unsigned, 3>, 4> palette{};
  palette[0] = expand565(c0);
  palette[1] = expand565(c1);
  for (std::size_t k = 0; k < 3; ++k) {
    if (c0 > c1) {
      palette[2][k] = (2 * palette[0][k] + palette[1][k]) / 3;
      palette[3][k] = (palette[0][k] + 2 * palette[1][k]) / 3;
    } else {
      palette[2][k] = (palette[0][k] + palette[1][k]) / 2;
      palette[3][k] = 0;  // transparent black in BC1; never produced for opaque maps
    }
  }
  const std::uint32_t bits = get_le32(block + 4);
  for (int i = 0; i < 16; ++i) {
    const auto& p = palette[(bits >> (2 * i)) & 3];
    for (std::size_t k = 0; k < 3; ++k) {
      rgb[i][k] = static_cast<std::uint8_t>(p[k]);
    }
  }
}

namespace {

// A BC4 block's eight values: its two endpoints, then six interpolated, or four and 0 and 255.
std::array<unsigned, 8> bc4_palette(const std::byte* block) noexcept {
  const auto a0 = static_cast<unsigned>(block[0]);
  const auto a1 = static_cast<unsigned>(block[1]);
  std::array<unsigned, 8> palette{a0, a1, 0, 0, 0, 0, 0, 0};
  if (a0 > a1) {
    for (unsigned i = 1; i < 7; ++i) {
      palette[i + 1] = ((7 - i) * a0 + i * a1) / 7;
    }
  } else {
    for (unsigned i = 1; i < 5; ++i) {
      palette[i + 1] = ((5 - i) * a0 + i * a1) / 5;
    }
    palette[6] = 0;
    palette[7] = 255;
  }
  return palette;
}

// 48 bits of 3-bit indices, little-endian.
std::uint64_t bc4_indices(const std::byte* block) noexcept {
  return std::uint64_t{get_le16(block + 2)} | (std::uint64_t{get_le32(block + 4)} << 16);
}

// A BC4 block of 8-bit depth codes widened to the uint16 scale: the palette widened once.
void decode_bc4_depth(const std::byte* block, std::uint16_t out[16]) noexcept {
  const std::array<unsigned, 8> palette = bc4_palette(block);
  std::array<std::uint16_t, 8> wide{};
  for (std::size_t i = 0; i < 8; ++i) {
    wide[i] = widen_depth(palette[i], kDepth8Empty, kDepth8MaxCode);
  }
  const std::uint64_t bits = bc4_indices(block);
  for (int i = 0; i < 16; ++i) {
    out[i] = wide[(bits >> (3 * i)) & 7];
  }
}

}  // namespace

void decode_bc4_block(const std::byte* block, std::uint8_t values[16]) noexcept {
  const std::array<unsigned, 8> palette = bc4_palette(block);
  const std::uint64_t bits = bc4_indices(block);
  for (int i = 0; i < 16; ++i) {
    values[i] = static_cast<std::uint8_t>(palette[(bits >> (3 * i)) & 7]);
  }
}

void decode_dxt3_alpha(const std::byte* block, std::uint8_t alpha4[16]) noexcept {
  for (std::size_t i = 0; i < 8; ++i) {
    const auto b = static_cast<unsigned>(block[i]);
    alpha4[2 * i] = static_cast<std::uint8_t>(b & 0x0F);
    alpha4[2 * i + 1] = static_cast<std::uint8_t>(b >> 4);
  }
}

// dxt3's depth lies in its colour blocks' alpha; etc2_eac's is empty where the colour block's
// alpha says so.
void decode_depth_block(Codec c, std::span<const std::byte> colour,
                        std::span<const std::byte> depth, std::size_t block,
                        std::uint16_t d[16]) noexcept {
  if (c == Codec::dxt3) {
    std::uint8_t alpha[16];
    decode_dxt3_alpha(colour.data() + block * 16, alpha);
    for (int i = 0; i < 16; ++i) {
      d[i] = widen_depth(alpha[i], kDepth4Empty, kDepth4MaxCode);
    }
  } else if (c == Codec::etc2_eac) {
    bool opaque[16];
    etc::block_opacity(get_be64(colour.data() + block * 8), opaque);
    // EAC's eight values widened once per block, not per texel.
    const std::uint64_t w = get_be64(depth.data() + block * 8);
    std::array<std::uint16_t, 8> wide = etc::eac_palette(w);
    for (std::uint16_t& v : wide) {
      v = widen_depth(v, kDepth11MaxCode + 1, kDepth11MaxCode);
    }
    for (unsigned i = 0; i < 16; ++i) {
      d[i] = opaque[i] ? wide[etc::eac_entry(w, i)] : kDepthEmpty;
    }
  } else {
    decode_bc4_depth(depth.data() + block * 8, d);
  }
}

void decode_maps(Codec c, std::uint32_t resolution, std::span<const std::byte> colour,
                 std::span<const std::byte> depth, std::span<std::uint8_t> rgb_out,
                 std::span<std::uint16_t> depth_out) noexcept {
  const std::uint32_t r = resolution;
  const bool want_colour = !rgb_out.empty();
  if (c == Codec::raw) {
    // Little-endian uint16 depth codes copied as they are: a little-endian host's (asserted
    // in light_field_file.cpp, which also uses them in place).
    if (want_colour) {
      std::memcpy(rgb_out.data(), colour.data(), colour.size());
    }
    std::memcpy(depth_out.data(), depth.data(), depth.size());
    return;
  }
  // Block by block, each block's palette made once (its depth codes widened once, not per
  // texel) and its texels written row by row: decoding is what opening a block-coded light
  // field costs, 5 million blocks at 642 cameras of 256x256.
  const std::uint32_t blocks = r / 4;
  // dxt3's colour blocks carry its 8 bytes of depth before their BC1 colour.
  const std::size_t colour_stride = c == Codec::dxt3 ? 16 : 8;
  const std::size_t bc1_offset = c == Codec::dxt3 ? 8 : 0;
  for (std::uint32_t by = 0; by < blocks; ++by) {
    for (std::uint32_t bx = 0; bx < blocks; ++bx) {
      const std::size_t b = std::size_t{by} * blocks + bx;
      std::uint16_t d[16];
      decode_depth_block(c, colour, depth, b, d);
      const std::size_t t0 = std::size_t{by} * 4 * r + std::size_t{bx} * 4;
      if (want_colour) {
        std::uint8_t rgb[16][3];
        if (c == Codec::etc2_eac) {
          bool opaque[16];
          decode_etc2_a1_block(colour.data() + b * 8, rgb, opaque);
        } else {
          decode_bc1_block(colour.data() + b * colour_stride + bc1_offset, rgb);
        }
        for (std::size_t row = 0; row < 4; ++row) {
          std::memcpy(rgb_out.data() + (t0 + row * r) * 3, rgb[row * 4], 12);
        }
      }
      for (std::size_t row = 0; row < 4; ++row) {
        std::memcpy(depth_out.data() + t0 + row * r, d + row * 4, 8);
      }
    }
  }
}

}  // namespace lfr::lf
