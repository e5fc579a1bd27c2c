// A camera's depth code at a texel, exactly as the CPU's decoder gives it (storage/codec.cpp),
// from the depth texture the host uploaded: R16UI codes (0xFFFF empty), or the file's own
// blocks, one block an RG32UI texel (a quarter of R16UI's memory), decoded here: with
// DEPTH_BC4 1 bc1_bc4's BC4, with DEPTH_EAC 1 etc2_eac's EAC R11, whose coverage is the ETC2
// colour's punch-through alpha. Not as RGTC1 or EAC textures: GL leaves the precision of BC4's
// interpolated values to the driver (llvmpipe's differ from the integer decoder's by one in
// ~18 % of random texels), and the pyramid, the agreement tests and parity with the CPU need
// the exact codes. The host defines DEPTH_BC4, DEPTH_EAC and COLOUR_ETC2 and inserts this
// before the shader's body, so every name carries its precision.

// Where texel `at` of camera `cam`'s map (or pyramid) of `size` texels lies in its array
// texture: MAP_TILES x MAP_TILES maps to a layer, along a layer's rows (the host's MapTiling;
// one a layer wherever the driver has a layer per camera). MAP_TILES, PYRAMID_WIDTH and
// PYRAMID_HEIGHT come from the host.
highp ivec3 map_at(highp int cam, highp ivec2 at, highp ivec2 size) {
#if MAP_TILES == 1
  return ivec3(at, cam);
#else
  highp int i = cam % (MAP_TILES * MAP_TILES);
  return ivec3(at + ivec2(i % MAP_TILES, i / MAP_TILES) * size, cam / (MAP_TILES * MAP_TILES));
#endif
}

// The colour maps (a map a tile of a layer: map_at()), declared here for the depth of
// etc2_eac: as the driver samples them (RGB8, or the file's blocks where it has the format),
// or with COLOUR_ETC2 1 etc2_eac's ETC2 blocks, one block an RG32UI texel (its big-endian
// word's high and low halves), decoded here as etc::texel_colour decodes them: a driver
// without ETC2 in its hardware (llvmpipe, desktop GPUs) would expand the blocks to RGBA8 at
// upload, four times their memory. colour_texel(): the texel's colour and its opacity (1: on
// the object).
#if COLOUR_ETC2
uniform highp usampler2DArray u_colour;

// etc_tables.hpp's kIntensity (table t's four at 4 t) and kDistance.
const highp int kEtcIntensity[32] =
    int[32](2, 8, -2, -8, 5, 17, -5, -17, 9, 29, -9, -29, 13, 42, -13, -42, 18, 60, -18, -60,
            24, 80, -24, -80, 33, 106, -33, -106, 47, 183, -47, -183);
const highp int kEtcDistance[8] = int[8](3, 6, 11, 16, 23, 32, 41, 64);

highp int extend4(highp uint v) { return int((v << 4) | v); }
highp int extend5(highp uint v) { return int((v << 3) | (v >> 2)); }
highp int extend6(highp uint v) { return int((v << 2) | (v >> 4)); }
highp int extend7(highp uint v) { return int((v << 1) | (v >> 6)); }

// The block's word (w.x: bits 63..32, w.y: 31..0) and texel (x, y) of it: its pixel index,
// the mode (etc::header: a second differential colour out of range in red: T, else green: H,
// else blue: planar) and whether it is opaque (index 2 transparent in a block that is not,
// but for planar blocks).
struct EtcTexel {
  highp uvec2 w;
  highp uint index;
  highp ivec3 first;   // the differential mode's 5-bit colours
  highp ivec3 second;
  bool t, h, planar, opaque;
};
// The differential reading of a block's high word: its two 5-bit colours per channel, the
// second out of range selecting another mode.
void etc_colours(highp uint hi, out highp ivec3 first, out highp ivec3 second) {
  first = ivec3(int((hi >> 27) & 31u), int((hi >> 19) & 31u), int((hi >> 11) & 31u));
  highp ivec3 delta = ivec3(int(((hi >> 24) & 7u) ^ 4u), int(((hi >> 16) & 7u) ^ 4u),
                            int(((hi >> 8) & 7u) ^ 4u)) - 4;
  second = first + delta;
}
bool etc_out(highp int c) { return c < 0 || c > 31; }
bool etc_planar(highp ivec3 second) {
  return !etc_out(second.x) && !etc_out(second.y) && etc_out(second.z);
}

EtcTexel etc_texel(highp ivec3 texel) {
  EtcTexel e;
  e.w = texelFetch(u_colour, ivec3(texel.xy >> 2, texel.z), 0).rg;
  highp int i = ((texel.x & 3) << 2) | (texel.y & 3);
  e.index = (((e.w.y >> (16 + i)) & 1u) << 1) | ((e.w.y >> i) & 1u);
  etc_colours(e.w.x, e.first, e.second);
  e.t = etc_out(e.second.x);
  e.h = !e.t && etc_out(e.second.y);
  e.planar = etc_planar(e.second);
  e.opaque = (e.w.x & 2u) != 0u || e.planar || e.index != 2u;
  return e;
}

// Whether every texel of the block at `block` is transparent (off the object): not opaque,
// not planar, and every pixel index 2.
bool etc_block_empty(highp ivec3 block) {
  highp uvec2 w = texelFetch(u_colour, block, 0).rg;
  highp ivec3 first;
  highp ivec3 second;
  etc_colours(w.x, first, second);
  return (w.x & 2u) == 0u && !etc_planar(second) && w.y == 0xFFFF0000u;
}

bool colour_opaque(highp ivec3 texel) { return etc_texel(texel).opaque; }

highp vec4 colour_texel(highp ivec3 texel) {
  EtcTexel e = etc_texel(texel);
  if (!e.opaque) {
    return vec4(0.0);
  }
  highp uint hi = e.w.x;
  highp uint lo = e.w.y;
  highp ivec3 c;
  if (e.planar) {
    highp ivec3 o = ivec3(extend6((hi >> 25) & 63u),
                          extend7((((hi >> 24) & 1u) << 6) | ((hi >> 17) & 63u)),
                          extend6((((hi >> 16) & 1u) << 5) | (((hi >> 11) & 3u) << 3) |
                                  ((hi >> 7) & 7u)));
    highp ivec3 dh = ivec3(extend6((((hi >> 2) & 31u) << 1) | (hi & 1u)),
                           extend7((lo >> 25) & 127u), extend6((lo >> 19) & 63u)) - o;
    highp ivec3 dv = ivec3(extend6((lo >> 13) & 63u), extend7((lo >> 6) & 127u),
                           extend6(lo & 63u)) - o;
    c = (texel.x & 3) * dh + (texel.y & 3) * dv + 4 * o + 2;
    c = ivec3(c.x >> 2, c.y >> 2, c.z >> 2);
  } else if (e.t || e.h) {
    highp ivec3 c1;
    highp ivec3 c2;
    highp int d;
    if (e.t) {
      c1 = ivec3(extend4((((hi >> 27) & 3u) << 2) | ((hi >> 24) & 3u)), extend4((hi >> 20) & 15u),
                 extend4((hi >> 16) & 15u));
      c2 = ivec3(extend4((hi >> 12) & 15u), extend4((hi >> 8) & 15u), extend4((hi >> 4) & 15u));
      d = kEtcDistance[(((hi >> 2) & 3u) << 1) | (hi & 1u)];
    } else {
      highp uint r1 = (hi >> 27) & 15u;
      highp uint g1 = (((hi >> 24) & 7u) << 1) | ((hi >> 20) & 1u);
      highp uint b1 = (((hi >> 19) & 1u) << 3) | ((hi >> 15) & 7u);
      highp uint r2 = (hi >> 11) & 15u;
      highp uint g2 = (hi >> 7) & 15u;
      highp uint b2 = (hi >> 3) & 15u;
      // The distance's lowest bit is the order of the two base colours.
      highp uint order = ((r1 << 8) | (g1 << 4) | b1) >= ((r2 << 8) | (g2 << 4) | b2) ? 1u : 0u;
      c1 = ivec3(extend4(r1), extend4(g1), extend4(b1));
      c2 = ivec3(extend4(r2), extend4(g2), extend4(b2));
      d = kEtcDistance[(((hi >> 2) & 1u) << 2) | ((hi & 1u) << 1) | order];
    }
    // T: c1, c2 + d, c2, c2 - d; H: c1 + d, c1 - d, c2 + d, c2 - d.
    if (e.t) {
      c = e.index == 0u ? c1 : c2 + (e.index == 1u ? d : (e.index == 2u ? 0 : -d));
    } else {
      c = (e.index < 2u ? c1 : c2) + ((e.index & 1u) == 0u ? d : -d);
    }
  } else {
    // Differential: the texel's half (columns 2, 3 or, flipped, rows 2, 3), its base and its
    // table's modifier (0 for index 0 in a block that is not opaque).
    bool second_half = ((hi & 1u) != 0u ? (texel.y & 3) : (texel.x & 3)) >= 2;
    highp ivec3 level = second_half ? e.second : e.first;
    highp ivec3 base = ivec3(extend5(uint(level.x)), extend5(uint(level.y)), extend5(uint(level.z)));
    highp uint table = second_half ? (hi >> 2) & 7u : (hi >> 5) & 7u;
    highp int m = (hi & 2u) == 0u && e.index == 0u ? 0 : kEtcIntensity[4u * table + e.index];
    c = base + m;
  }
  return vec4(vec3(clamp(c, 0, 255)) / 255.0, 1.0);
}
#else
uniform highp sampler2DArray u_colour;

bool colour_opaque(highp ivec3 texel) { return texelFetch(u_colour, texel, 0).a >= 0.5; }
highp vec4 colour_texel(highp ivec3 texel) { return texelFetch(u_colour, texel, 0); }
#endif

// An 8-bit depth code widened to the uint16 scale as the codec widens it (255: empty): the
// pyramid, too, holds 8-bit codes with the blocks (RG8UI, half of RG16UI).
highp uint widen_code8(highp uint c) {
  // (c * 65534 + 127) / 254, exactly for c <= 254.
  highp uint wide = c * 258u + (c >= 64u ? 1u : 0u) + (c >= 191u ? 1u : 0u);
  return c == 255u ? 65535u : wide;
}

#if DEPTH_BC4
uniform highp usampler2DArray u_depth;

// Bc4Block::entry: palette entry k of a block with endpoints a0, a1, as an 8-bit code (255:
// empty). Without branches (the lanes of a SIMD group take different ones): entry 0 is a0, 1 is
// a1, k >= 2 weighs them (d + 1 - k) : (k - 1) over d = 7, or d = 5 with 6 and 7 meaning 0 and
// 255.
highp uint bc4_entry(highp uint a0, highp uint a1, highp uint k) {
  bool seven = a0 > a1;
  highp uint w1 = k == 0u ? 0u : (k == 1u ? (seven ? 7u : 5u) : k - 1u);
  highp uint sum = ((seven ? 7u : 5u) - w1) * a0 + w1 * a1;
  // sum <= 1785: / 7 and / 5 as 16-bit reciprocals, exact over that range (no 32-bit divide).
  return seven ? (sum * 9363u) >> 16 : (k < 6u ? (sum * 13108u) >> 16 : (k == 6u ? 0u : 255u));
}

highp uint depth_code(highp ivec3 texel) {
  // The block's 8 bytes, little-endian: the endpoints a0 and a1, then 16 3-bit indices.
  highp uvec2 b = texelFetch(u_depth, ivec3(texel.xy >> 2, texel.z), 0).rg;
  highp int bit = 16 + 3 * (((texel.y & 3) << 2) | (texel.x & 3));
  highp uint k = (bit < 32 ? (b.x >> bit) | (b.y << (32 - bit)) : b.y >> (bit - 32)) & 7u;
  return widen_code8(bc4_entry(b.x & 255u, (b.x >> 8) & 255u, k));
}

// Bc4Block::bounds: a range that holds every non-empty 8-bit code of the block at `block` (x > y:
// every texel empty), from its endpoints: the palette lies between them, but for the five-value
// mode's 0 and an endpoint of 255 (empty), whose neighbouring entry then bounds the rest. The
// pyramid's finest cells (a block each) are these, or all but, so they are not uploaded.
highp uvec2 bc4_bounds(highp ivec3 block) {
  highp uvec2 b = texelFetch(u_depth, block, 0).rg;
  highp uint a0 = b.x & 255u;
  highp uint a1 = (b.x >> 8) & 255u;
  // The 16 indices in two words: 0..9 (30 bits) and 10..15 (18 bits); kLow is bit 0 of each.
  highp uint lo = (b.x >> 16) | ((b.y & 0x3FFFu) << 16);
  highp uint hi = b.y >> 14;
  const highp uint kLow = 0x09249249u;
  bool seven = a0 > a1;
  // Seven values from a0 down to a1; five from a0 up to a1, 6 meaning 0 and 7 empty: an index
  // is 6 where, XORed with 1, its three bits are all set; all are 7 where the words are all ones.
  highp uint x = lo ^ kLow;
  highp uint y = hi ^ kLow;
  bool zero =
      !seven && ((x & (x >> 1) & (x >> 2) & kLow) | (y & (y >> 1) & (y >> 2) & 0x9249u)) != 0u;
  bool empty = !seven && ((lo == 0x3FFFFFFFu && hi == 0x3FFFFu) || (a0 == 255u && !zero));
  highp uint low = seven ? a1 : a0;
  highp uint high = seven ? a0 : a1;
  // An endpoint of 255 is empty: the entry beside it bounds the others.
  high = high == 255u ? bc4_entry(a0, a1, seven ? 2u : 5u) : high;
  high = !seven && a0 == 255u ? 0u : high;
  return empty ? uvec2(255u, 0u) : uvec2(zero ? 0u : low, high);
}
highp uvec2 block_bounds(highp ivec3 block) {
  highp uvec2 b = bc4_bounds(block);
  return uvec2(widen_code8(b.x), widen_code8(b.y));
}

#elif DEPTH_EAC
// A block's big-endian 64-bit word as (bits 63..32, bits 31..0): base 8 bits, multiplier 4,
// table 4, then 16 3-bit indices, texel (x, y)'s at bit 45 - 3 (4 x + y).
uniform highp usampler2DArray u_depth;

// EAC's modifier tables (etc_tables.hpp's kEac): each is -m0..-m3 then m0 - 1..m3 - 1, so a
// table is its four magnitudes, four bits each (a table of 16 entries, not 128, for a
// software rasteriser that looks each up lane by lane).
const highp uint kEacMagnitudes[16] = uint[16](0xF963u, 0xDA73u, 0xD852u, 0xD642u, 0xC863u, 0xB973u,
                                              0xB874u, 0xB853u, 0xA862u, 0xA852u, 0xA842u, 0xA752u,
                                              0xA743u, 0xA321u, 0x9864u, 0x9753u);

// The codec's widening of an 11-bit value to the uint16 scale, (v * 65534 + 1023) / 2047 =
// 32 v + (30 v + 1023) / 2047, that division as a 17-bit reciprocal (exact for v <= 2047; no
// 32-bit divide).
highp uint eac_widen(highp uint v) { return 32u * v + (((30u * v + 1023u) * 65569u) >> 27); }

// etc::eac_depth_texel, then empty where the colour is transparent (etc::texel_opaque).
highp uint depth_code(highp ivec3 texel) {
  highp uvec2 w = texelFetch(u_depth, ivec3(texel.xy >> 2, texel.z), 0).rg;
  bool opaque = colour_opaque(texel);
  highp int bit = 45 - 3 * (((texel.x & 3) << 2) | (texel.y & 3));
  // The index's three bits: in the high word, the low one, or (bit 30) across the two.
  highp uint k = (bit >= 32 ? w.x >> (bit - 32) : (w.y >> bit) | (bit == 30 ? w.x << 2 : 0u)) & 7u;
  highp int m = int((kEacMagnitudes[(w.x >> 16) & 15u] >> ((k & 3u) * 4u)) & 15u);
  highp int modifier = k < 4u ? -m : m - 1;
  highp int multiplier = int((w.x >> 20) & 15u);
  highp int step = multiplier == 0 ? modifier : modifier * multiplier * 8;
  highp uint v = uint(clamp(int(w.x >> 24) * 8 + 4 + step, 0, 2047));
  return opaque ? eac_widen(v) : 65535u;
}

#if COLOUR_ETC2
// A range that holds every code of the EAC block at `block` (x > y: every texel empty, which
// the ETC2 colour block says): its table's extreme values, the largest magnitude (every
// table's last) either way. The pyramid's finest cells (a block each), not uploaded.
highp uvec2 block_bounds(highp ivec3 block) {
  highp uvec2 w = texelFetch(u_depth, block, 0).rg;
  highp int m = int(kEacMagnitudes[(w.x >> 16) & 15u] >> 12);
  highp int multiplier = int((w.x >> 20) & 15u);
  highp int step = multiplier == 0 ? 1 : multiplier * 8;
  highp int centre = int(w.x >> 24) * 8 + 4;
  highp uint lo = eac_widen(uint(clamp(centre - m * step, 0, 2047)));
  highp uint hi = eac_widen(uint(clamp(centre + (m - 1) * step, 0, 2047)));
  return etc_block_empty(block) ? uvec2(65535u, 0u) : uvec2(lo, hi);
}
#endif
#else
uniform highp usampler2DArray u_depth;

highp uint depth_code(highp ivec3 texel) { return texelFetch(u_depth, texel, 0).r; }
#endif

// The pyramid's finest cells are the depth blocks' own bounds (block_bounds), not uploaded.
#define FINEST_IN_BLOCKS (DEPTH_BC4 || (DEPTH_EAC && COLOUR_ETC2))
