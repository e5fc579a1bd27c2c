// ETC2 RGB8 punch-through alpha and EAC R11 block decoding, as the Khronos Data Format
// Specification defines them (formats every OpenGL ES 3.0 driver samples natively). A block
// is a 64-bit big-endian word; its texels are indexed column by column (texel (x, y) is index
// 4x + y). Every bit pattern is a valid block, so a file's blocks need no checking first.
#include <algorithm>
#include <array>
#include <cstdint>

#include "lfr/lf/storage/codec.hpp"
#include "lfr/platform/byte_order.hpp"
#include "storage/etc_tables.hpp"

namespace lfr::lf {
namespace {

using etc::kDistance;
using etc::kIntensity;

constexpr unsigned bits(std::uint64_t w, unsigned high, unsigned count) noexcept {
  return static_cast<unsigned>((w >> (high + 1 - count)) & ((std::uint64_t{1} << count) - 1));
}
constexpr int extend4(unsigned v) noexcept {
  return static_cast<int>((v << 4) | v);
}
constexpr int extend5(unsigned v) noexcept {
  return static_cast<int>((v << 3) | (v >> 2));
}
constexpr int extend6(unsigned v) noexcept {
  return static_cast<int>((v << 2) | (v >> 4));
}
constexpr int extend7(unsigned v) noexcept {
  return static_cast<int>((v << 1) | (v >> 6));
}
constexpr std::uint8_t clamp255(int v) noexcept {
  return static_cast<std::uint8_t>(std::clamp(v, 0, 255));
}

// The 2-bit index of texel (x, y): its high bit in bits 31..16, its low bit in bits 15..0.
constexpr unsigned pixel_index(std::uint64_t w, unsigned x, unsigned y) noexcept {
  const unsigned i = x * 4 + y;
  return static_cast<unsigned>((((w >> (16 + i)) & 1) << 1) | ((w >> i) & 1));
}

using Rgb = std::array<int, 3>;

// A block's colours, made (and clamped) once per block so that its 16 texels only look them
// up: entries 0..3 are the pixel indices of T, H and the first half of a differential block,
// 4..7 its second half. An entry never set is a transparent (black) texel.
struct Palette {
  std::array<std::array<std::uint8_t, 3>, 8> rgb{};
  std::array<bool, 8> opaque{};
  void set(std::size_t e, const Rgb& c) noexcept {
    for (std::size_t k = 0; k < 3; ++k) {
      rgb[e][k] = clamp255(c[k]);
    }
    opaque[e] = true;
  }
};

// Each texel its palette entry: its pixel index, plus 4 in a differential block's second
// half (columns 2 and 3, or rows 2 and 3 where the block is flipped).
void paint(std::uint64_t w, const Palette& p, bool halves, bool flip, std::uint8_t rgb[16][3],
           bool opaque[16]) noexcept {
  for (unsigned y = 0; y < 4; ++y) {
    for (unsigned x = 0; x < 4; ++x) {
      const unsigned second = halves && (flip ? y : x) >= 2 ? 4 : 0;
      const unsigned e = pixel_index(w, x, y) + second;
      const unsigned t = y * 4 + x;
      rgb[t][0] = p.rgb[e][0];
      rgb[t][1] = p.rgb[e][1];
      rgb[t][2] = p.rgb[e][2];
      opaque[t] = p.opaque[e];
    }
  }
}

Rgb shifted(const Rgb& c, int d) noexcept {
  return {c[0] + d, c[1] + d, c[2] + d};
}

// T and H modes: four paint colours, each texel's index picks one; in a block that is not
// opaque, index 2 is transparent.
void paint_colours(bool opaque, const std::array<Rgb, 4>& colours, Palette& p) noexcept {
  for (std::size_t i = 0; i < 4; ++i) {
    if (opaque || i != 2) {
      p.set(i, colours[i]);
    }
  }
}

void decode_t(std::uint64_t w, bool opaque, Palette& p) noexcept {
  const Rgb c1{extend4((bits(w, 60, 2) << 2) | bits(w, 57, 2)), extend4(bits(w, 55, 4)),
               extend4(bits(w, 51, 4))};
  const Rgb c2{extend4(bits(w, 47, 4)), extend4(bits(w, 43, 4)), extend4(bits(w, 39, 4))};
  const int d = kDistance[(bits(w, 35, 2) << 1) | bits(w, 32, 1)];
  paint_colours(opaque, {c1, shifted(c2, d), c2, shifted(c2, -d)}, p);
}

void decode_h(std::uint64_t w, bool opaque, Palette& p) noexcept {
  const unsigned r1 = bits(w, 62, 4);
  const unsigned g1 = (bits(w, 58, 3) << 1) | bits(w, 52, 1);
  const unsigned b1 = (bits(w, 51, 1) << 3) | bits(w, 49, 3);
  const unsigned r2 = bits(w, 46, 4);
  const unsigned g2 = bits(w, 42, 4);
  const unsigned b2 = bits(w, 38, 4);
  // The distance's lowest bit is the order of the two base colours.
  const unsigned order = ((r1 << 8) | (g1 << 4) | b1) >= ((r2 << 8) | (g2 << 4) | b2) ? 1 : 0;
  const int d = kDistance[(bits(w, 34, 1) << 2) | (bits(w, 32, 1) << 1) | order];
  const Rgb c1{extend4(r1), extend4(g1), extend4(b1)};
  const Rgb c2{extend4(r2), extend4(g2), extend4(b2)};
  paint_colours(opaque, {shifted(c1, d), shifted(c1, -d), shifted(c2, d), shifted(c2, -d)}, p);
}

// Planar mode: always opaque, every texel its own colour (no palette).
void decode_planar(std::uint64_t w, std::uint8_t rgb[16][3], bool opaque[16]) noexcept {
  const Rgb o{extend6(bits(w, 62, 6)), extend7((bits(w, 56, 1) << 6) | bits(w, 54, 6)),
              extend6((bits(w, 48, 1) << 5) | (bits(w, 44, 2) << 3) | bits(w, 41, 3))};
  const Rgb h{extend6((bits(w, 38, 5) << 1) | bits(w, 32, 1)), extend7(bits(w, 31, 7)),
              extend6(bits(w, 24, 6))};
  const Rgb v{extend6(bits(w, 18, 6)), extend7(bits(w, 12, 7)), extend6(bits(w, 5, 6))};
  // (x (h - o) + y (v - o) + 4 o + 2) >> 2, by steps along each row: planar blocks are the
  // encoder's choice for smooth regions, so a good share of a file's blocks.
  for (std::size_t k = 0; k < 3; ++k) {
    const int dx = h[k] - o[k];
    const int dy = v[k] - o[k];
    int row = 4 * o[k] + 2;
    for (unsigned y = 0; y < 4; ++y, row += dy) {
      int value = row;
      for (unsigned x = 0; x < 4; ++x, value += dx) {
        rgb[y * 4 + x][k] = clamp255(value >> 2);
      }
    }
  }
  std::fill_n(opaque, 16, true);
}

// Differential mode: two half blocks, each a base colour and a table of modifiers added to
// all three channels. Where the block is not opaque, index 0 is the base itself and index 2
// transparent.
void decode_halves(std::uint64_t w, bool opaque, const std::array<Rgb, 2>& bases,
                   Palette& p) noexcept {
  const std::array<unsigned, 2> table{bits(w, 39, 3), bits(w, 36, 3)};
  for (std::size_t half = 0; half < 2; ++half) {
    for (std::size_t i = 0; i < 4; ++i) {
      if (opaque || i == 1 || i == 3) {
        p.set(half * 4 + i, shifted(bases[half], kIntensity[table[half]][i]));
      } else if (i == 0) {
        p.set(half * 4, bases[half]);
      }
    }
  }
}

}  // namespace

void decode_etc2_a1_block(const std::byte* block, std::uint8_t rgb[16][3],
                          bool opaque[16]) noexcept {
  const std::uint64_t w = get_be64(block);
  // Bit 33 says whether the block is opaque (ETC2 RGB8's "differential" bit, which this format
  // always reads as set): a 5-bit colour and a 3-bit signed difference per channel; a second
  // colour out of range selects the T (red), H (green) or planar (blue) mode instead.
  const bool is_opaque = bits(w, 33, 1) != 0;
  std::array<int, 3> first{};
  std::array<int, 3> second{};
  for (std::size_t k = 0; k < 3; ++k) {
    const unsigned high = 63 - 8 * static_cast<unsigned>(k);
    first[k] = static_cast<int>(bits(w, high, 5));
    const int delta = static_cast<int>(bits(w, high - 5, 3) ^ 4u) - 4;  // two's complement
    second[k] = first[k] + delta;
  }
  Palette p;
  bool halves = false;
  if (second[0] < 0 || second[0] > 31) {
    decode_t(w, is_opaque, p);
  } else if (second[1] < 0 || second[1] > 31) {
    decode_h(w, is_opaque, p);
  } else if (second[2] < 0 || second[2] > 31) {
    decode_planar(w, rgb, opaque);
    return;
  } else {
    const auto ext = [](int v) { return extend5(static_cast<unsigned>(v)); };
    decode_halves(w, is_opaque,
                  {Rgb{ext(first[0]), ext(first[1]), ext(first[2])},
                   Rgb{ext(second[0]), ext(second[1]), ext(second[2])}},
                  p);
    halves = true;
  }
  paint(w, p, halves, bits(w, 32, 1) != 0, rgb, opaque);
}

void decode_eac_r11_block(const std::byte* block, std::uint16_t values[16]) noexcept {
  const std::uint64_t w = get_be64(block);
  const std::array<std::uint16_t, 8> palette = etc::eac_palette(w);
  for (unsigned t = 0; t < 16; ++t) {
    values[t] = palette[etc::eac_entry(w, t)];
  }
}

}  // namespace lfr::lf
