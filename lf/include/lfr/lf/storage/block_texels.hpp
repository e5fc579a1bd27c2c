#pragma once
// One texel of a block-coded map, decoded where the map is stored: for a renderer that samples
// bc1_bc4 maps per fetch instead of holding them decoded (5 bytes a texel against the file's 1).
// Each gives exactly what decode_maps() writes for that texel. Texel i of a block is row
// i / 4, column i % 4. Inline: they sit in the renderers' innermost loops.

#include <array>
#include <cstddef>
#include <cstdint>

#include "lfr/lf/storage/codec.hpp"
#include "lfr/platform/byte_order.hpp"

namespace lfr::lf {

// A BC1 endpoint's 5:6:5 colour widened to 8 bits a channel (each channel's top bits repeated
// below it), as BC1 decoders widen it.
[[nodiscard]] constexpr std::array<unsigned, 3> expand565(unsigned c) noexcept {
  const unsigned r = (c >> 11) & 31u;
  const unsigned g = (c >> 5) & 63u;
  const unsigned b = c & 31u;
  return {(r << 3) | (r >> 2), (g << 2) | (g >> 4), (b << 3) | (b >> 2)};
}

// The block holding texel (tx, ty) of a map of `blocks_across` blocks a row, each `bytes` long,
// and the texel's index in it.
[[nodiscard]] inline const std::byte* block_of(const std::byte* map, std::uint32_t blocks_across,
                                               std::size_t bytes, std::uint32_t tx,
                                               std::uint32_t ty) noexcept {
  return map + (std::size_t{ty >> 2} * blocks_across + (tx >> 2)) * bytes;
}
[[nodiscard]] constexpr unsigned texel_in_block(std::uint32_t tx, std::uint32_t ty) noexcept {
  return ((ty & 3u) << 2) | (tx & 3u);
}

// Both decode without branches on the texel's index: neighbouring texels take different
// palette entries, and a branch per entry is mispredicted about half the time (a per-texel
// decoder with them rendered paper's views at 43 % of the decoded maps' speed). Divisions by 3,
// 5 and 7 are 16- and 17-bit reciprocals, exact over the sums they divide (<= 7 x 255).

// A BC4 block's depth codes, widened to the uint16 scale (kDepthEmpty where empty): what is
// common to its texels made once, for a bilinear footprint's texels that share a block.
class Bc4Block {
 public:
  explicit Bc4Block(const std::byte* block) noexcept
      : bits_(get_le64(block)),
        a0_(static_cast<unsigned>(bits_ & 255u)),
        a1_(static_cast<unsigned>((bits_ >> 8) & 255u)),
        seven_(a0_ > a1_),
        d_(seven_ ? 7u : 5u),
        reciprocal_(seven_ ? 9363u : 13108u) {}

  // Palette entry k (0..7) as an 8-bit code (kDepth8Empty: empty).
  [[nodiscard]] unsigned entry(unsigned k) const noexcept {
    // Entry 0 is a0, 1 is a1, k >= 2 weighs them (d + 1 - k) : (k - 1) over d = 7 (a0 > a1),
    // or over d = 5 with entries 6 and 7 meaning 0 and 255.
    const unsigned w1 = k == 0 ? 0u : (k == 1 ? d_ : k - 1);
    const unsigned sum = (d_ - w1) * a0_ + w1 * a1_;
    const unsigned mixed = (sum * reciprocal_) >> 16;
    return !seven_ && k >= 6 ? (k == 6 ? 0u : 255u) : mixed;
  }

  [[nodiscard]] std::uint16_t code(unsigned i) const noexcept {
    const unsigned c = entry(static_cast<unsigned>((bits_ >> (16 + 3 * i)) & 7u));
    // The codec's widening, (c * kDepthMaxCode + 127) / 254, for c <= 254.
    static_assert(kDepthMaxCode == 65534 && kDepth8MaxCode == 254);
    const unsigned wide = c * 258u + (c >= 64u ? 1u : 0u) + (c >= 191u ? 1u : 0u);
    return static_cast<std::uint16_t>(c == kDepth8Empty ? unsigned{kDepthEmpty} : wide);
  }

  // A range that holds every non-empty 8-bit code of the block (min > max: every texel empty),
  // from its endpoints without decoding its texels: the palette lies between them, but for the
  // five-value mode's 0 and an endpoint of 255 (empty), whose neighbouring entry then bounds
  // the rest. The encoder's endpoints are its blocks' extreme codes but where its fit moved one
  // a few codes past them, so this is DepthPyramid's finest cell (4x4 texels, one block),
  // narrowed, or all but: a renderer that keeps the blocks needs no finest level of its own.
  // depth_code.glsl's bc4_bounds() is this.
  struct Range {
    unsigned min;
    unsigned max;
  };
  [[nodiscard]] Range bounds() const noexcept {
    const std::uint64_t indices = bits_ >> 16;  // 16 3-bit indices
    // Bit 0 of each index: an index is 6 where, XORed with 1, its three bits are all set.
    constexpr std::uint64_t kLow = 0x249249249249u;
    const std::uint64_t x = indices ^ kLow;
    const bool zero = !seven_ && (x & (x >> 1) & (x >> 2) & kLow) != 0;
    const bool empty =
        !seven_ && (indices == 0xFFFFFFFFFFFFu || (a0_ == kDepth8Empty && !zero));  // all 7, or 255
    if (empty) {
      return {255u, 0u};
    }
    const unsigned low = seven_ ? a1_ : a0_;
    unsigned high = seven_ ? a0_ : a1_;
    if (high == kDepth8Empty) {
      high = !seven_ && a0_ == kDepth8Empty ? 0u : entry(seven_ ? 2u : 5u);
    }
    return {zero ? 0u : low, high};
  }

 private:
  std::uint64_t bits_;
  unsigned a0_;
  unsigned a1_;
  bool seven_;
  unsigned d_;
  unsigned reciprocal_;
};

// One texel's depth code of a BC4 block (Bc4Block's).
[[nodiscard]] inline std::uint16_t bc4_depth_texel(const std::byte* block, unsigned i) noexcept {
  return Bc4Block(block).code(i);
}

// A BC1 block's colour at texel i (opaque maps: the three-colour mode's fourth entry is black).
inline void bc1_texel(const std::byte* block, unsigned i, std::uint8_t rgb[3]) noexcept {
  // Per mode (four colours: c0 > c1) and entry, the endpoints' weights over 3 or 2.
  static constexpr unsigned kW0[2][4] = {{2, 0, 1, 0}, {3, 0, 2, 1}};
  static constexpr unsigned kW1[2][4] = {{0, 2, 1, 0}, {0, 3, 1, 2}};
  const auto ends = get_le32(block);
  const unsigned c0 = ends & 0xFFFFu;
  const unsigned c1 = ends >> 16;
  const unsigned k = (get_le32(block + 4) >> (2 * i)) & 3u;
  const unsigned four = c0 > c1 ? 1u : 0u;
  const unsigned w0 = kW0[four][k];
  const unsigned w1 = kW1[four][k];
  const std::array<unsigned, 3> e0 = expand565(c0);
  const std::array<unsigned, 3> e1 = expand565(c1);
  for (std::size_t ch = 0; ch < 3; ++ch) {
    const unsigned sum = w0 * e0[ch] + w1 * e1[ch];
    rgb[ch] = static_cast<std::uint8_t>(four != 0 ? (sum * 43691u) >> 17 : sum >> 1);
  }
}

}  // namespace lfr::lf
