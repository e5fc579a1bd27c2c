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
using etc::kEac;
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

// A decoded texel: transparent ones are black.
struct Out {
  std::uint8_t (*rgb)[3];
  bool* opaque;
  void set(unsigned x, unsigned y, const Rgb& c) const noexcept {
    for (std::size_t k = 0; k < 3; ++k) {
      rgb[y * 4 + x][k] = clamp255(c[k]);
    }
    opaque[y * 4 + x] = true;
  }
  void clear(unsigned x, unsigned y) const noexcept {
    rgb[y * 4 + x][0] = rgb[y * 4 + x][1] = rgb[y * 4 + x][2] = 0;
    opaque[y * 4 + x] = false;
  }
};

// T and H modes: four paint colours, each texel's index picks one; in a block that is not
// opaque, index 2 is transparent.
void paint(std::uint64_t w, bool opaque, const std::array<Rgb, 4>& p, const Out& out) noexcept {
  for (unsigned y = 0; y < 4; ++y) {
    for (unsigned x = 0; x < 4; ++x) {
      const unsigned i = pixel_index(w, x, y);
      if (!opaque && i == 2) {
        out.clear(x, y);
      } else {
        out.set(x, y, p[i]);
      }
    }
  }
}

Rgb shifted(const Rgb& c, int d) noexcept {
  return {c[0] + d, c[1] + d, c[2] + d};
}

void decode_t(std::uint64_t w, bool opaque, const Out& out) noexcept {
  const Rgb c1{extend4((bits(w, 60, 2) << 2) | bits(w, 57, 2)), extend4(bits(w, 55, 4)),
               extend4(bits(w, 51, 4))};
  const Rgb c2{extend4(bits(w, 47, 4)), extend4(bits(w, 43, 4)), extend4(bits(w, 39, 4))};
  const int d = kDistance[(bits(w, 35, 2) << 1) | bits(w, 32, 1)];
  paint(w, opaque, {c1, shifted(c2, d), c2, shifted(c2, -d)}, out);
}

void decode_h(std::uint64_t w, bool opaque, const Out& out) noexcept {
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
  paint(w, opaque, {shifted(c1, d), shifted(c1, -d), shifted(c2, d), shifted(c2, -d)}, out);
}

// Planar mode: always opaque.
void decode_planar(std::uint64_t w, const Out& out) noexcept {
  const Rgb o{extend6(bits(w, 62, 6)), extend7((bits(w, 56, 1) << 6) | bits(w, 54, 6)),
              extend6((bits(w, 48, 1) << 5) | (bits(w, 44, 2) << 3) | bits(w, 41, 3))};
  const Rgb h{extend6((bits(w, 38, 5) << 1) | bits(w, 32, 1)), extend7(bits(w, 31, 7)),
              extend6(bits(w, 24, 6))};
  const Rgb v{extend6(bits(w, 18, 6)), extend7(bits(w, 12, 7)), extend6(bits(w, 5, 6))};
  for (unsigned y = 0; y < 4; ++y) {
    for (unsigned x = 0; x < 4; ++x) {
      const int xi = static_cast<int>(x);
      const int yi = static_cast<int>(y);
      Rgb c{};
      for (std::size_t k = 0; k < 3; ++k) {
        c[k] = (xi * (h[k] - o[k]) + yi * (v[k] - o[k]) + 4 * o[k] + 2) >> 2;
      }
      out.set(x, y, c);
    }
  }
}

// Differential mode: two half blocks, each a base colour and a table of modifiers added to
// all three channels. Where the block is not opaque, index 0 is the base itself and index 2
// transparent.
void decode_halves(std::uint64_t w, bool opaque, const Rgb& base1, const Rgb& base2,
                   const Out& out) noexcept {
  const bool flip = bits(w, 32, 1) != 0;
  const std::array<unsigned, 2> table{bits(w, 39, 3), bits(w, 36, 3)};
  for (unsigned y = 0; y < 4; ++y) {
    for (unsigned x = 0; x < 4; ++x) {
      const std::size_t half = (flip ? y : x) < 2 ? 0 : 1;
      const unsigned i = pixel_index(w, x, y);
      if (!opaque && i == 2) {
        out.clear(x, y);
        continue;
      }
      const int m = !opaque && i == 0 ? 0 : kIntensity[table[half]][i];
      out.set(x, y, shifted(half == 0 ? base1 : base2, m));
    }
  }
}

}  // namespace

void decode_etc2_a1_block(const std::byte* block, std::uint8_t rgb[16][3],
                          bool opaque[16]) noexcept {
  const std::uint64_t w = get_be64(block);
  const Out out{rgb, opaque};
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
  if (second[0] < 0 || second[0] > 31) {
    decode_t(w, is_opaque, out);
  } else if (second[1] < 0 || second[1] > 31) {
    decode_h(w, is_opaque, out);
  } else if (second[2] < 0 || second[2] > 31) {
    decode_planar(w, out);
  } else {
    const auto ext = [](int v) { return extend5(static_cast<unsigned>(v)); };
    decode_halves(w, is_opaque, {ext(first[0]), ext(first[1]), ext(first[2])},
                  {ext(second[0]), ext(second[1]), ext(second[2])}, out);
  }
}

void decode_eac_r11_block(const std::byte* block, std::uint16_t values[16]) noexcept {
  const std::uint64_t w = get_be64(block);
  const unsigned base = bits(w, 63, 8);
  const unsigned multiplier = bits(w, 55, 4);
  const unsigned table = bits(w, 51, 4);
  for (unsigned x = 0; x < 4; ++x) {
    for (unsigned y = 0; y < 4; ++y) {
      const unsigned index = bits(w, 47 - 3 * (x * 4 + y), 3);
      values[y * 4 + x] = etc::r11_value(base, multiplier, kEac[table][index]);
    }
  }
}

}  // namespace lfr::lf
