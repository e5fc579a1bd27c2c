#pragma once
// ETC2's and EAC's tables and the R11 value rule, shared by the decoders (etc_blocks.cpp,
// etc_texels.hpp) and lfr's encoder (offline/etc_encoder.cpp), so that the encoder searches
// exactly what the decoders read. Inline so that the inner loops see through them.

#include <algorithm>
#include <array>
#include <cstdint>

namespace lfr::lf::etc {

// ETC1's intensity modifiers by table, for pixel index values 0..3 (+a, +b, -a, -b).
inline constexpr std::array<std::array<int, 4>, 8> kIntensity{{{2, 8, -2, -8},
                                                               {5, 17, -5, -17},
                                                               {9, 29, -9, -29},
                                                               {13, 42, -13, -42},
                                                               {18, 60, -18, -60},
                                                               {24, 80, -24, -80},
                                                               {33, 106, -33, -106},
                                                               {47, 183, -47, -183}}};

// The T and H modes' distances.
inline constexpr std::array<int, 8> kDistance{3, 6, 11, 16, 23, 32, 41, 64};

// EAC's modifiers by table, for the 3-bit pixel index.
inline constexpr std::array<std::array<int, 8>, 16> kEac{{{-3, -6, -9, -15, 2, 5, 8, 14},
                                                          {-3, -7, -10, -13, 2, 6, 9, 12},
                                                          {-2, -5, -8, -13, 1, 4, 7, 12},
                                                          {-2, -4, -6, -13, 1, 3, 5, 12},
                                                          {-3, -6, -8, -12, 2, 5, 7, 11},
                                                          {-3, -7, -9, -11, 2, 6, 8, 10},
                                                          {-4, -7, -8, -11, 3, 6, 7, 10},
                                                          {-3, -5, -8, -11, 2, 4, 7, 10},
                                                          {-2, -6, -8, -10, 1, 5, 7, 9},
                                                          {-2, -5, -8, -10, 1, 4, 7, 9},
                                                          {-2, -4, -8, -10, 1, 3, 7, 9},
                                                          {-2, -5, -7, -10, 1, 4, 6, 9},
                                                          {-3, -4, -7, -10, 2, 3, 6, 9},
                                                          {-1, -2, -3, -10, 0, 1, 2, 9},
                                                          {-4, -6, -8, -9, 3, 5, 7, 8},
                                                          {-3, -5, -7, -9, 2, 4, 6, 8}}};

// An R11 texel's value (0..2047) from its block's base codeword, multiplier and the texel's
// modifier. A multiplier of 0 steps by 1 instead of 8 (the finest, for nearly flat blocks).
[[nodiscard]] constexpr std::uint16_t r11_value(unsigned base, unsigned multiplier,
                                                int modifier) noexcept {
  const int step = multiplier == 0 ? modifier : modifier * static_cast<int>(multiplier) * 8;
  return static_cast<std::uint16_t>(std::clamp(static_cast<int>(base) * 8 + 4 + step, 0, 2047));
}

// Texel (x, y) of a block's row-major index t: its place in the block's index bits, which
// run column by column.
[[nodiscard]] constexpr unsigned index_bit(unsigned t) noexcept {
  return (t % 4) * 4 + t / 4;
}

// The eight values an EAC R11 base, multiplier and table give (the encoder scores its
// candidates against them); a block's (its 64 bits, big-endian as read), which its 3-bit
// indices choose from, and row-major texel t's index: decoders make the values once per block.
[[nodiscard]] constexpr std::array<std::uint16_t, 8> eac_values(unsigned base, unsigned multiplier,
                                                                std::size_t table) noexcept {
  std::array<std::uint16_t, 8> values{};
  for (std::size_t i = 0; i < 8; ++i) {
    values[i] = r11_value(base, multiplier, kEac[table][i]);
  }
  return values;
}
[[nodiscard]] constexpr std::array<std::uint16_t, 8> eac_palette(std::uint64_t w) noexcept {
  return eac_values(static_cast<unsigned>(w >> 56), static_cast<unsigned>((w >> 52) & 0xF),
                    static_cast<std::size_t>((w >> 48) & 0xF));
}
[[nodiscard]] constexpr unsigned eac_entry(std::uint64_t w, unsigned t) noexcept {
  return static_cast<unsigned>((w >> (45 - 3 * index_bit(t))) & 7);
}

}  // namespace lfr::lf::etc
