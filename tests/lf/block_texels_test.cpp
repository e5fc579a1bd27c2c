// Texels decoded where they are stored (what a renderer sampling bc1_bc4 or etc2_eac blocks
// reads) are what decode_maps() writes for them: random blocks, every palette and mode of each
// codec, every texel.
#include "lfr/lf/storage/block_texels.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "lfr/lf/storage/codec.hpp"
#include "lfr/lf/storage/etc_texels.hpp"
#include "lfr/platform/byte_order.hpp"

namespace {

TEST(BlockTexels, DecodeWhatTheMapDecoderDecodes) {
  constexpr std::uint32_t kRes = 64;  // 256 blocks
  constexpr std::uint32_t kAcross = kRes / 4;
  std::mt19937 rng(11);
  std::vector<std::byte> colour(std::size_t{kAcross} * kAcross * 8);
  std::vector<std::byte> depth(colour.size());
  for (auto* blocks : {&colour, &depth}) {
    for (auto& b : *blocks) {
      b = static_cast<std::byte>(rng());
    }
  }
  // Blocks of one value and of the empty code too, which random bytes all but never give.
  depth[0] = depth[1] = std::byte{0xFF};
  depth[8] = depth[9] = std::byte{0x40};
  std::vector<std::uint8_t> rgb(std::size_t{kRes} * kRes * 3);
  std::vector<std::uint16_t> codes(std::size_t{kRes} * kRes);
  lfr::lf::decode_maps(lfr::lf::Codec::bc1_bc4, kRes, colour, depth, rgb, codes);
  std::size_t empty = 0;
  for (std::uint32_t ty = 0; ty < kRes; ++ty) {
    for (std::uint32_t tx = 0; tx < kRes; ++tx) {
      const std::size_t t = std::size_t{ty} * kRes + tx;
      const unsigned i = lfr::lf::texel_in_block(tx, ty);
      const std::uint16_t code =
          lfr::lf::bc4_depth_texel(lfr::lf::block_of(depth.data(), kAcross, 8, tx, ty), i);
      ASSERT_EQ(code, codes[t]) << tx << ", " << ty;
      empty += code == lfr::lf::kDepthEmpty ? 1 : 0;
      std::uint8_t c[3];
      lfr::lf::bc1_texel(lfr::lf::block_of(colour.data(), kAcross, 8, tx, ty), i, c);
      for (std::size_t ch = 0; ch < 3; ++ch) {
        ASSERT_EQ(c[ch], rgb[t * 3 + ch]) << tx << ", " << ty << " channel " << ch;
      }
    }
  }
  EXPECT_GT(empty, 16u) << "empty texels are read too";
}

TEST(EtcTexels, DecodeWhatTheMapDecoderDecodes) {
  namespace etc = lfr::lf::etc;
  constexpr std::uint32_t kRes = 128;  // 1,024 blocks: every mode, opaque or not, many times
  constexpr std::uint32_t kAcross = kRes / 4;
  std::mt19937 rng(12);
  std::vector<std::byte> colour(std::size_t{kAcross} * kAcross * 8);
  std::vector<std::byte> depth(colour.size());
  for (auto* blocks : {&colour, &depth}) {
    for (auto& b : *blocks) {
      b = static_cast<std::byte>(rng());
    }
  }
  std::vector<std::uint8_t> rgb(std::size_t{kRes} * kRes * 3);
  std::vector<std::uint16_t> codes(std::size_t{kRes} * kRes);
  lfr::lf::decode_maps(lfr::lf::Codec::etc2_eac, kRes, colour, depth, rgb, codes);
  std::array<std::array<std::size_t, 2>, 4> blocks_seen{};  // by mode and opacity
  std::size_t transparent = 0;
  for (std::uint32_t ty = 0; ty < kRes; ++ty) {
    for (std::uint32_t tx = 0; tx < kRes; ++tx) {
      const std::size_t t = std::size_t{ty} * kRes + tx;
      const std::uint64_t c = lfr::get_be64(lfr::lf::block_of(colour.data(), kAcross, 8, tx, ty));
      const std::uint64_t d = lfr::get_be64(lfr::lf::block_of(depth.data(), kAcross, 8, tx, ty));
      const unsigned x = tx & 3u;
      const unsigned y = ty & 3u;
      const bool opaque = etc::texel_opaque(c, x, y);
      const std::uint16_t code = opaque ? etc::eac_depth_texel(d, x, y) : lfr::lf::kDepthEmpty;
      ASSERT_EQ(code, codes[t]) << tx << ", " << ty;
      std::uint8_t texel[3];
      ASSERT_EQ(etc::texel_colour(c, x, y, texel), opaque) << tx << ", " << ty;
      for (std::size_t ch = 0; ch < 3; ++ch) {
        ASSERT_EQ(texel[ch], rgb[t * 3 + ch]) << tx << ", " << ty << " channel " << ch;
      }
      transparent += opaque ? 0 : 1;
      if (x == 0 && y == 0) {
        const etc::Header h = etc::header(c);
        ++blocks_seen[static_cast<std::size_t>(h.mode)][h.opaque ? 1 : 0];
      }
    }
  }
  for (std::size_t mode = 0; mode < 4; ++mode) {
    EXPECT_GT(blocks_seen[mode][0], 4u) << "mode " << mode << ", not opaque";
    EXPECT_GT(blocks_seen[mode][1], 4u) << "mode " << mode << ", opaque";
  }
  EXPECT_GT(transparent, 256u);
}

}  // namespace
