// ETC2 RGB8 punch-through alpha and EAC R11 block decoding, as the Khronos Data Format
// Specification defines them (formats every OpenGL ES 3.0 driver samples natively). A block
// is a 64-bit big-endian word; its texels are indexed column by column (texel (x, y) is index
// 4x + y). Every bit pattern is a valid block, so a file's blocks need no checking first.
#include <algorithm>
#include <array>
#include <cstdint>

#include "lfr/lf/storage/codec.hpp"
#include "lfr/lf/storage/etc_texels.hpp"
#include "lfr/platform/byte_order.hpp"

namespace lfr::lf {
namespace {

using etc::Header;
using etc::Mode;
using etc::Rgb;

// A block's colours, made (and clamped) once per block so that its 16 texels only look them
// up: entries 0..3 are the pixel indices of T, H and the first half of a differential block,
// 4..7 its second half. An entry never set is a transparent (black) texel.
struct Palette {
  std::array<std::array<std::uint8_t, 3>, 8> rgb{};
  std::array<bool, 8> opaque{};
  void set(std::size_t e, const Rgb& c) noexcept {
    for (std::size_t k = 0; k < 3; ++k) {
      rgb[e][k] = etc::clamp255(c[k]);
    }
    opaque[e] = true;
  }
};

// Each texel its palette entry: its pixel index, plus 4 in a differential block's second
// half.
void paint(std::uint64_t w, const Palette& p, bool halves, std::uint8_t rgb[16][3],
           bool opaque[16]) noexcept {
  for (unsigned y = 0; y < 4; ++y) {
    for (unsigned x = 0; x < 4; ++x) {
      const unsigned second = halves ? 4 * etc::half_of(w, x, y) : 0;
      const unsigned e = etc::pixel_index(w, x, y) + second;
      const unsigned t = y * 4 + x;
      rgb[t][0] = p.rgb[e][0];
      rgb[t][1] = p.rgb[e][1];
      rgb[t][2] = p.rgb[e][2];
      opaque[t] = p.opaque[e];
    }
  }
}

// The palette entries the block's pixel indices choose from, all but the transparent ones
// (etc::transparent_index) set.
void set_entries(const Header& h, std::size_t first, const std::array<Rgb, 4>& colours,
                 Palette& p) noexcept {
  for (unsigned i = 0; i < 4; ++i) {
    if (!etc::transparent_index(h, i)) {
      p.set(first + i, colours[i]);
    }
  }
}

// Planar mode: always opaque, every texel its own colour (no palette), by steps along each
// row: planar blocks are the encoder's choice for smooth regions, so a good share of a
// file's blocks.
void decode_planar(std::uint64_t w, std::uint8_t rgb[16][3], bool opaque[16]) noexcept {
  const etc::Plane p = etc::plane(w);
  for (std::size_t k = 0; k < 3; ++k) {
    const int dx = p.h[k] - p.o[k];
    const int dy = p.v[k] - p.o[k];
    int row = 4 * p.o[k] + 2;
    for (unsigned y = 0; y < 4; ++y, row += dy) {
      int value = row;
      for (unsigned x = 0; x < 4; ++x, value += dx) {
        rgb[y * 4 + x][k] = etc::clamp255(value >> 2);
      }
    }
  }
  std::fill_n(opaque, 16, true);
}

}  // namespace

void decode_etc2_a1_block(const std::byte* block, std::uint8_t rgb[16][3],
                          bool opaque[16]) noexcept {
  const std::uint64_t w = get_be64(block);
  const Header h = etc::header(w);
  Palette p;
  switch (h.mode) {
    case Mode::t:
      set_entries(h, 0, etc::t_colours(w), p);
      break;
    case Mode::h:
      set_entries(h, 0, etc::h_colours(w), p);
      break;
    case Mode::planar:
      decode_planar(w, rgb, opaque);
      return;
    case Mode::differential:
      // Two half blocks, each a base colour and a table of modifiers added to all three
      // channels.
      for (unsigned half = 0; half < 2; ++half) {
        const Rgb base = etc::half_base(h, half);
        std::array<Rgb, 4> colours{};
        for (unsigned i = 0; i < 4; ++i) {
          colours[i] = etc::shifted(base, etc::modifier(etc::half_table(w, half), i, h.opaque));
        }
        set_entries(h, std::size_t{4} * half, colours, p);
      }
      break;
  }
  paint(w, p, h.mode == Mode::differential, rgb, opaque);
}

void decode_eac_r11_block(const std::byte* block, std::uint16_t values[16]) noexcept {
  const std::uint64_t w = get_be64(block);
  const std::array<std::uint16_t, 8> palette = etc::eac_palette(w);
  for (unsigned t = 0; t < 16; ++t) {
    values[t] = palette[etc::eac_entry(w, t)];
  }
}

}  // namespace lfr::lf
