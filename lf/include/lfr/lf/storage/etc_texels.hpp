#pragma once
// ETC2 RGB8 punch-through alpha and EAC R11 read texel by texel where the blocks lie: what
// the block decoder (etc_blocks.cpp) is made of, and what a renderer that samples etc2_eac
// maps in their blocks calls per fetch (CpuRenderer with PreparedMaps::blocks). A block is
// its 64 bits as read big-endian; texel (x, y) is column x, row y. Inline, for the renderers'
// innermost loops.

#include <algorithm>
#include <array>
#include <cstdint>

#include "lfr/lf/storage/codec.hpp"
#include "lfr/lf/storage/etc_tables.hpp"

namespace lfr::lf::etc {

// The `count` bits of w whose highest is bit `high`.
[[nodiscard]] constexpr unsigned bits(std::uint64_t w, unsigned high, unsigned count) noexcept {
  return static_cast<unsigned>((w >> (high + 1 - count)) & ((std::uint64_t{1} << count) - 1));
}
[[nodiscard]] constexpr int extend4(unsigned v) noexcept {
  return static_cast<int>((v << 4) | v);
}
[[nodiscard]] constexpr int extend5(unsigned v) noexcept {
  return static_cast<int>((v << 3) | (v >> 2));
}
[[nodiscard]] constexpr int extend6(unsigned v) noexcept {
  return static_cast<int>((v << 2) | (v >> 4));
}
[[nodiscard]] constexpr int extend7(unsigned v) noexcept {
  return static_cast<int>((v << 1) | (v >> 6));
}
[[nodiscard]] constexpr std::uint8_t clamp255(int v) noexcept {
  return static_cast<std::uint8_t>(std::clamp(v, 0, 255));
}

// The 2-bit index of texel (x, y): its high bit in bits 31..16, its low bit in bits 15..0
// (column by column: texel (x, y) is bit 4x + y).
[[nodiscard]] constexpr unsigned pixel_index(std::uint64_t w, unsigned x, unsigned y) noexcept {
  const unsigned i = x * 4 + y;
  return static_cast<unsigned>((((w >> (16 + i)) & 1) << 1) | ((w >> i) & 1));
}

using Rgb = std::array<int, 3>;

// Bit 33 says whether the block is opaque (ETC2 RGB8's "differential" bit, which this format
// always reads as set): a 5-bit colour and a 3-bit signed difference per channel; a second
// colour out of range selects the T (red), H (green) or planar (blue) mode instead.
enum class Mode : std::uint8_t { differential, t, h, planar };
struct Header {
  Mode mode;
  bool opaque;
  Rgb first;  // the differential mode's 5-bit base colours (unextended)
  Rgb second;
};
[[nodiscard]] constexpr Header header(std::uint64_t w) noexcept {
  Header h{Mode::differential, bits(w, 33, 1) != 0, {}, {}};
  for (std::size_t k = 0; k < 3; ++k) {
    const unsigned high = 63 - 8 * static_cast<unsigned>(k);
    h.first[k] = static_cast<int>(bits(w, high, 5));
    const int delta = static_cast<int>(bits(w, high - 5, 3) ^ 4u) - 4;  // two's complement
    h.second[k] = h.first[k] + delta;
  }
  const auto out = [](int v) { return v < 0 || v > 31; };
  if (out(h.second[0])) {
    h.mode = Mode::t;
  } else if (out(h.second[1])) {
    h.mode = Mode::h;
  } else if (out(h.second[2])) {
    h.mode = Mode::planar;
  }
  return h;
}

[[nodiscard]] constexpr Rgb shifted(const Rgb& c, int d) noexcept {
  return {c[0] + d, c[1] + d, c[2] + d};
}

// The T and H modes' four paint colours (unclamped), which the pixel indices choose from.
[[nodiscard]] constexpr std::array<Rgb, 4> t_colours(std::uint64_t w) noexcept {
  const Rgb c1{extend4((bits(w, 60, 2) << 2) | bits(w, 57, 2)), extend4(bits(w, 55, 4)),
               extend4(bits(w, 51, 4))};
  const Rgb c2{extend4(bits(w, 47, 4)), extend4(bits(w, 43, 4)), extend4(bits(w, 39, 4))};
  const int d = kDistance[(bits(w, 35, 2) << 1) | bits(w, 32, 1)];
  return {c1, shifted(c2, d), c2, shifted(c2, -d)};
}
[[nodiscard]] constexpr std::array<Rgb, 4> h_colours(std::uint64_t w) noexcept {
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
  return {shifted(c1, d), shifted(c1, -d), shifted(c2, d), shifted(c2, -d)};
}

// The planar mode's three colours: at texel (0, 0), one texel past the top row's end (h) and
// one past the left column's end (v). Texel (x, y) is (x (h - o) + y (v - o) + 4 o + 2) >> 2.
struct Plane {
  Rgb o;
  Rgb h;
  Rgb v;
};
[[nodiscard]] constexpr Plane plane(std::uint64_t w) noexcept {
  return {{extend6(bits(w, 62, 6)), extend7((bits(w, 56, 1) << 6) | bits(w, 54, 6)),
           extend6((bits(w, 48, 1) << 5) | (bits(w, 44, 2) << 3) | bits(w, 41, 3))},
          {extend6((bits(w, 38, 5) << 1) | bits(w, 32, 1)), extend7(bits(w, 31, 7)),
           extend6(bits(w, 24, 6))},
          {extend6(bits(w, 18, 6)), extend7(bits(w, 12, 7)), extend6(bits(w, 5, 6))}};
}

// The differential mode's half of texel (x, y) (0 or 1: columns 2 and 3, or rows 2 and 3
// where the block is flipped), its base colour and its modifier table.
[[nodiscard]] constexpr unsigned half_of(std::uint64_t w, unsigned x, unsigned y) noexcept {
  return (bits(w, 32, 1) != 0 ? y : x) >= 2 ? 1 : 0;
}
[[nodiscard]] constexpr Rgb half_base(const Header& h, unsigned half) noexcept {
  const Rgb& c = half == 0 ? h.first : h.second;
  return {extend5(static_cast<unsigned>(c[0])), extend5(static_cast<unsigned>(c[1])),
          extend5(static_cast<unsigned>(c[2]))};
}
[[nodiscard]] constexpr unsigned half_table(std::uint64_t w, unsigned half) noexcept {
  return half == 0 ? bits(w, 39, 3) : bits(w, 36, 3);
}
// The modifier that pixel index `index` adds with `table`: in a block that is not opaque,
// index 0 is the base itself (and index 2 transparent).
[[nodiscard]] constexpr int modifier(unsigned table, unsigned index, bool opaque) noexcept {
  return !opaque && index == 0 ? 0 : kIntensity[table][index];
}

// Whether a block that is not opaque leaves pixel index `index` transparent: index 2 in every
// mode but planar (always opaque).
[[nodiscard]] constexpr bool transparent_index(const Header& h, unsigned index) noexcept {
  return !h.opaque && h.mode != Mode::planar && index == 2;
}

// Whether texel (x, y) of the block is opaque (the object's coverage, for etc2_eac's depth):
// transparent_index() without branches on the mode, which neighbouring blocks change (a
// third of a light field's blocks are planar, most of the rest differential).
[[nodiscard]] constexpr bool texel_opaque(std::uint64_t w, unsigned x, unsigned y) noexcept {
  const auto out = [w](unsigned k) {  // channel k's second colour out of range: 1, else 0
    const unsigned high = 63 - 8 * k;
    const unsigned second = bits(w, high, 5) + (bits(w, high - 5, 3) ^ 4u) - 4u;
    return second > 31u ? 1u : 0u;  // below 0 wraps round to above 31
  };
  const unsigned planar = ((out(0) | out(1)) ^ 1u) & out(2);
  const unsigned index_two = pixel_index(w, x, y) == 2 ? 1u : 0u;
  return ((bits(w, 33, 1) ^ 1u) & index_two & (planar ^ 1u)) == 0;
}

// Every texel's opacity (row-major texel t is (t % 4, t / 4)), the block's mode found once:
// what a decoder of depth alone needs of the colour block.
inline void block_opacity(std::uint64_t w, bool opaque[16]) noexcept {
  const Header h = header(w);
  for (unsigned t = 0; t < 16; ++t) {
    opaque[t] = !transparent_index(h, pixel_index(w, t % 4, t / 4));
  }
}

// Texel (x, y)'s colour into rgb, and whether it is opaque; a transparent texel is black, as
// decode_etc2_a1_block() gives it.
inline bool texel_colour(std::uint64_t w, unsigned x, unsigned y, std::uint8_t rgb[3]) noexcept {
  const Header h = header(w);
  const unsigned index = pixel_index(w, x, y);
  Rgb c{};
  if (transparent_index(h, index)) {
    rgb[0] = rgb[1] = rgb[2] = 0;
    return false;
  }
  switch (h.mode) {
    case Mode::t:
      c = t_colours(w)[index];
      break;
    case Mode::h:
      c = h_colours(w)[index];
      break;
    case Mode::planar: {
      const Plane p = plane(w);
      const auto ix = static_cast<int>(x);
      const auto iy = static_cast<int>(y);
      for (std::size_t k = 0; k < 3; ++k) {
        c[k] = (ix * (p.h[k] - p.o[k]) + iy * (p.v[k] - p.o[k]) + 4 * p.o[k] + 2) >> 2;
      }
      break;
    }
    case Mode::differential: {
      const unsigned half = half_of(w, x, y);
      c = shifted(half_base(h, half), modifier(half_table(w, half), index, h.opaque));
      break;
    }
  }
  for (std::size_t k = 0; k < 3; ++k) {
    rgb[k] = clamp255(c[k]);
  }
  return true;
}

// Texel (x, y)'s EAC R11 value widened to the uint16 depth scale (as decode_maps() widens
// etc2_eac's depth; its coverage is the colour block's, texel_opaque()).
[[nodiscard]] constexpr std::uint16_t eac_depth_texel(std::uint64_t w, unsigned x,
                                                      unsigned y) noexcept {
  const std::uint16_t v =
      r11_value(static_cast<unsigned>(w >> 56), static_cast<unsigned>((w >> 52) & 0xF),
                kEac[static_cast<std::size_t>((w >> 48) & 0xF)][eac_entry(w, y * 4 + x)]);
  return static_cast<std::uint16_t>((unsigned{v} * kDepthMaxCode + kDepth11MaxCode / 2) /
                                    kDepth11MaxCode);
}

}  // namespace lfr::lf::etc
