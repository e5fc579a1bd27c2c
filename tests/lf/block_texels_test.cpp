// Texels decoded where they are stored (what a renderer sampling bc1_bc4 or etc2_eac blocks
// reads) are what decode_maps() writes for them: random blocks, every palette and mode of each
// codec, every texel.
#include "lfr/lf/storage/block_texels.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "lfr/lf/offline/acquisition.hpp"
#include "lfr/lf/offline/codec_encoder.hpp"
#include "lfr/lf/render/depth_pyramid.hpp"
#include "lfr/lf/storage/codec.hpp"
#include "lfr/lf/storage/etc_texels.hpp"
#include "lfr/platform/byte_order.hpp"
#include "mesh_support.hpp"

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

// decode_depth_block(), which the warp decodes a part of a map with as it renders, gives each
// block's codes as decode_maps() gives the whole map's, for every block codec, on random
// blocks (and decode_maps() with colour decodes the same depth as without).
TEST(BlockTexels, DepthBlockIsWhatTheMapDecoderDecodes) {
  constexpr std::uint32_t kRes = 64;
  constexpr std::uint32_t kAcross = kRes / 4;
  std::mt19937 rng(13);
  for (const auto codec :
       {lfr::lf::Codec::dxt3, lfr::lf::Codec::bc1_bc4, lfr::lf::Codec::etc2_eac}) {
    std::vector<std::byte> colour(lfr::lf::colour_map_bytes(codec, kRes));
    std::vector<std::byte> depth(lfr::lf::depth_map_bytes(codec, kRes));
    for (auto* blocks : {&colour, &depth}) {
      for (auto& b : *blocks) {
        b = static_cast<std::byte>(rng());
      }
    }
    std::vector<std::uint8_t> rgb(std::size_t{kRes} * kRes * 3);
    std::vector<std::uint16_t> codes(std::size_t{kRes} * kRes);
    std::vector<std::uint16_t> alone(codes.size());
    lfr::lf::decode_maps(codec, kRes, colour, depth, rgb, codes);
    lfr::lf::decode_maps(codec, kRes, colour, depth, {}, alone);
    EXPECT_EQ(codes, alone) << lfr::lf::name(codec);
    for (std::uint32_t b = 0; b < kAcross * kAcross; ++b) {
      std::uint16_t d[16];
      lfr::lf::decode_depth_block(codec, colour, depth, b, d);
      for (unsigned i = 0; i < 16; ++i) {
        const std::size_t t =
            (std::size_t{b / kAcross} * 4 + i / 4) * kRes + (b % kAcross) * 4 + i % 4;
        ASSERT_EQ(d[i], codes[t]) << lfr::lf::name(codec) << " block " << b << " texel " << i;
      }
    }
  }
}

std::uint16_t widen8(unsigned c) {  // the codec's widening of an 8-bit depth code
  return c == lfr::lf::kDepth8Empty
             ? lfr::lf::kDepthEmpty
             : static_cast<std::uint16_t>((c * unsigned{lfr::lf::kDepthMaxCode} + 127u) / 254u);
}

// A renderer that keeps bc1_bc4's blocks reads the finest pyramid cells from the blocks'
// endpoints (Bc4Block::bounds): they must hold every code of the block's texels, and be empty
// only where every texel is, on random blocks and on those an encoder makes at silhouettes
// (empty texels beside near ones, endpoints of 255, the entry for 0).
TEST(BlockTexels, BoundsHoldEveryCodeOfTheBlock) {
  std::mt19937 rng(13);
  std::vector<std::uint64_t> blocks(4096);
  for (auto& b : blocks) {
    b = (std::uint64_t{rng()} << 32) | rng();
  }
  // Index fields of one entry or two (all 7: empty in the five-value mode; 0 and 6; 1 and 7),
  // under endpoints that make those empty or not.
  const std::array<std::uint64_t, 5> fields{0xFFFFFFFFFFFFu, 0x0u, 0xDB6DB6DB6DB6u & 0xFFFFFFu,
                                            0x249249249249u | 0xFFF000000000u, 0xDB6DB6DB6DB6u};
  const std::array<std::array<unsigned, 2>, 5> ends{
      {{255, 255}, {10, 255}, {255, 10}, {0, 0}, {7, 9}}};
  for (const std::uint64_t f : fields) {
    for (const auto& e : ends) {
      blocks.push_back(e[0] | (std::uint64_t{e[1]} << 8) | (f << 16));
    }
  }
  std::size_t empty = 0;
  for (const std::uint64_t bits : blocks) {
    std::array<std::byte, 8> bytes{};
    for (unsigned i = 0; i < 8; ++i) {
      bytes[i] = static_cast<std::byte>((bits >> (8 * i)) & 255u);
    }
    const lfr::lf::Bc4Block block(bytes.data());
    const lfr::lf::Bc4Block::Range r = block.bounds();
    bool all_empty = true;
    for (unsigned i = 0; i < 16; ++i) {
      const std::uint16_t code = block.code(i);
      if (code == lfr::lf::kDepthEmpty) {
        continue;
      }
      all_empty = false;
      ASSERT_LE(widen8(r.min), code) << std::hex << bits << " texel " << std::dec << i;
      ASSERT_GE(widen8(r.max), code) << std::hex << bits << " texel " << std::dec << i;
    }
    if (r.min > r.max) {
      ASSERT_TRUE(all_empty) << std::hex << bits;
      ++empty;
    }
  }
  EXPECT_GE(empty, 3u) << "empty blocks are met and known as empty";
}

// For the blocks the encoder makes the bounds are the pyramid's finest cells over the decoded
// codes or all but: empty where they are, and hardly wider (a near sphere before a far one:
// silhouettes over the background and over the other sphere).
TEST(BlockTexels, BoundsOfEncodedBlocksAreThePyramidsFinestCells) {
  if (!lfr::lf::can_encode(lfr::lf::Codec::bc1_bc4)) {
    GTEST_SKIP() << "this build has no bc1_bc4 encoder";
  }
  lfr::lf::Mesh mesh = lfr::testing::sphere_mesh({0.0f, 0.0f, 0.0f}, 0.1f, 4);
  lfr::testing::append_mesh(mesh, lfr::testing::sphere_mesh({0.09f, 0.05f, 0.02f}, 0.05f, 4));
  lfr::lf::AcquisitionOptions o;
  o.level = 1;
  o.resolution = 64;
  const auto lf = lfr::lf::acquire(mesh, o).value();
  const std::uint32_t res = lf.info.resolution;
  const std::uint32_t cams = lf.info.cameras;
  const auto maps =
      lfr::lf::encode_maps(lfr::lf::Codec::bc1_bc4, res, cams, lf.colour, lf.depth, 1).value();
  const std::size_t texels = std::size_t{res} * res;
  std::vector<std::uint16_t> codes(texels * cams);
  const std::span<const std::byte> blocks(maps.depth);
  for (std::uint32_t cam = 0; cam < cams; ++cam) {
    lfr::lf::decode_maps(lfr::lf::Codec::bc1_bc4, res, {},
                         blocks.subspan(cam * texels / 2, texels / 2), {},
                         std::span(codes).subspan(cam * texels, texels));
  }
  const auto pyramid = lfr::lf::DepthPyramid::create(codes, res, cams).value();
  const std::uint32_t across = res / 4;
  ASSERT_EQ(pyramid.level_cells(0), across);
  std::array<std::size_t, 2> seen{};  // empty, not
  double slack = 0.0;                 // the bounds' widening over the cells, in widened codes
  for (std::uint32_t cam = 0; cam < cams; ++cam) {
    for (std::uint32_t by = 0; by < across; ++by) {
      for (std::uint32_t bx = 0; bx < across; ++bx) {
        const std::size_t b = (std::size_t{cam} * across + by) * across + bx;
        const lfr::lf::Bc4Block::Range r = lfr::lf::Bc4Block(maps.depth.data() + b * 8).bounds();
        const lfr::lf::DepthPyramid::Range cell = pyramid.cell(cam, 0, bx, by);
        ASSERT_EQ(r.min > r.max, cell.empty()) << cam << ": " << bx << ", " << by;
        ++seen[cell.empty() ? 0 : 1];
        if (!cell.empty()) {
          ASSERT_LE(widen8(r.min), cell.min) << cam << ": " << bx << ", " << by;
          ASSERT_GE(widen8(r.max), cell.max) << cam << ": " << bx << ", " << by;
          slack += static_cast<double>((cell.min - widen8(r.min)) + (widen8(r.max) - cell.max));
        }
      }
    }
  }
  // The encoder's endpoints are the blocks' extreme codes but where its fit moved them (about
  // a fifth of the blocks, by a few codes): the search prunes as with the cells.
  EXPECT_LT(slack / 258.0 / static_cast<double>(seen[1]), 1.0) << "8-bit codes a block";
  EXPECT_GT(seen[0], 1000u);
  EXPECT_GT(seen[1], 1000u);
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
