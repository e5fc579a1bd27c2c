// A camera's depth code at a texel, exactly as the CPU's decoder gives it (storage/codec.cpp),
// from the depth texture the host uploaded: R16UI codes (0xFFFF empty), or the file's own
// blocks, one block an RG32UI texel (a quarter of R16UI's memory), decoded here: with
// DEPTH_BC4 1 bc1_bc4's BC4, with DEPTH_EAC 1 etc2_eac's EAC R11, whose coverage is the ETC2
// colour's punch-through alpha. Not as RGTC1 or EAC textures: GL leaves the precision of BC4's
// interpolated values to the driver (llvmpipe's differ from the integer decoder's by one in
// ~18 % of random texels), and the pyramid, the agreement tests and parity with the CPU need
// the exact codes. The host defines DEPTH_BC4 and DEPTH_EAC and inserts this before the
// shader's body, so every name carries its precision.

// The colour maps (one layer a camera), declared here for the depth of etc2_eac.
uniform highp sampler2DArray u_colour;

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

// etc::eac_depth_texel, then empty where the colour is transparent (etc::texel_opaque).
highp uint depth_code(highp ivec3 texel) {
  highp uvec2 w = texelFetch(u_depth, ivec3(texel.xy >> 2, texel.z), 0).rg;
  bool opaque = texelFetch(u_colour, texel, 0).a >= 0.5;
  highp int bit = 45 - 3 * (((texel.x & 3) << 2) | (texel.y & 3));
  // The index's three bits: in the high word, the low one, or (bit 30) across the two.
  highp uint k = (bit >= 32 ? w.x >> (bit - 32) : (w.y >> bit) | (bit == 30 ? w.x << 2 : 0u)) & 7u;
  highp int m = int((kEacMagnitudes[(w.x >> 16) & 15u] >> ((k & 3u) * 4u)) & 15u);
  highp int modifier = k < 4u ? -m : m - 1;
  highp int multiplier = int((w.x >> 20) & 15u);
  highp int step = multiplier == 0 ? modifier : modifier * multiplier * 8;
  highp uint v = uint(clamp(int(w.x >> 24) * 8 + 4 + step, 0, 2047));
  // The codec's widening to the uint16 scale, (v * 65534 + 1023) / 2047 = 32 v + (30 v +
  // 1023) / 2047, that division as a 17-bit reciprocal (exact for v <= 2047; no 32-bit divide).
  return opaque ? 32u * v + (((30u * v + 1023u) * 65569u) >> 27) : 65535u;
}
#else
uniform highp usampler2DArray u_depth;

highp uint depth_code(highp ivec3 texel) { return texelFetch(u_depth, texel, 0).r; }
#endif
