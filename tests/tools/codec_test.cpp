// Block codecs: lfr's own decoders (lf, runtime) against libsquish (the offline encoder and
// an oracle), and what each codec costs.
#include <squish.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "lfr/lf/offline/codec_encoder.hpp"
#include "lfr/lf/render/cpu_renderer.hpp"
#include "lfr/lf/storage/codec.hpp"
#include "lfr/lf/storage/light_field_file.hpp"

namespace {

using lfr::lf::Codec;

TEST(Bc1Decoder, MatchesLibsquishOnRandomBlocks) {
  std::mt19937 rng(3);
  for (int n = 0; n < 2000; ++n) {
    std::uint8_t block[8];
    for (auto& b : block) {
      b = static_cast<std::uint8_t>(rng());
    }
    if (n % 2 == 0) {  // keep both palette modes covered
      std::swap(block[0], block[2]);
      std::swap(block[1], block[3]);
    }
    std::uint8_t ours[16][3];
    lfr::lf::decode_bc1_block(reinterpret_cast<const std::byte*>(block), ours);
    std::uint8_t theirs[64];
    squish::Decompress(theirs, block, squish::kDxt1);
    for (int i = 0; i < 16; ++i) {
      for (int k = 0; k < 3; ++k) {
        // libsquish rounds the 1/3 and 2/3 points; the hardware formula truncates: <= 1 apart.
        ASSERT_NEAR(ours[i][k], theirs[i * 4 + k], 1) << "block " << n << " texel " << i;
      }
    }
  }
}

TEST(Bc4Decoder, ReproducesEncodedValuesAndKeepsEmptyExact) {
  std::mt19937 rng(4);
  for (int n = 0; n < 500; ++n) {
    std::uint8_t rgba[64] = {};
    const int base = static_cast<int>(rng() % 200);
    for (int i = 0; i < 16; ++i) {
      const bool empty = n % 3 == 0 && rng() % 4 == 0;
      rgba[i * 4] = empty ? 255 : static_cast<std::uint8_t>(base + static_cast<int>(rng() % 40));
    }
    std::uint8_t block[8];
    squish::CompressImage(rgba, 4, 4, block, squish::kBc4);
    std::uint8_t values[16];
    lfr::lf::decode_bc4_block(reinterpret_cast<const std::byte*>(block), values);
    for (int i = 0; i < 16; ++i) {
      if (rgba[i * 4] == 255) {
        ASSERT_EQ(values[i], 255) << "an empty texel must stay empty";
      } else {
        ASSERT_NEAR(values[i], rgba[i * 4], 6) << "block " << n;
      }
    }
  }
}

// Smooth synthetic maps with a disk of "object" in each, like parabolic maps.
struct Maps {
  std::uint32_t r = 32;
  std::uint32_t cameras = 12;
  std::vector<std::byte> rgb;
  std::vector<std::byte> depth;
  Maps() {
    rgb.resize(std::size_t{cameras} * r * r * 3);
    depth.resize(std::size_t{cameras} * r * r * 2);
    for (std::uint32_t c = 0; c < cameras; ++c) {
      for (std::uint32_t y = 0; y < r; ++y) {
        for (std::uint32_t x = 0; x < r; ++x) {
          const std::size_t t = (std::size_t{c} * r + y) * r + x;
          const float dx = (float(x) + 0.5f) / float(r) - 0.5f;
          const float dy = (float(y) + 0.5f) / float(r) - 0.5f;
          const bool inside = dx * dx + dy * dy < 0.16f;
          std::uint16_t code = lfr::lf::kDepthEmpty;
          if (inside) {
            code = static_cast<std::uint16_t>(30000 + 20000 * (dx * dx + dy * dy) + 500 * c);
          }
          std::memcpy(depth.data() + t * 2, &code, 2);
          rgb[t * 3 + 0] = static_cast<std::byte>(inside ? 128 + 100 * dx : 0);
          rgb[t * 3 + 1] = static_cast<std::byte>(inside ? 128 + 100 * dy : 0);
          rgb[t * 3 + 2] = static_cast<std::byte>(inside ? 40 + 10 * c : 0);
        }
      }
    }
  }
};

class CodecRoundTrip : public ::testing::TestWithParam<Codec> {};

TEST_P(CodecRoundTrip, DecodesCloseToTheRawMapsAndKeepsCoverage) {
  const Maps m;
  const Codec codec = GetParam();
  const auto enc = lfr::lf::encode_maps(codec, m.r, m.cameras, m.rgb, m.depth, 2).value();
  ASSERT_EQ(enc.colour.size(), lfr::lf::colour_map_bytes(codec, m.r) * m.cameras);
  ASSERT_EQ(enc.depth.size(), lfr::lf::depth_map_bytes(codec, m.r) * m.cameras);
  const std::size_t texels = std::size_t{m.r} * m.r;
  double colour_error = 0.0;
  double depth_error = 0.0;
  std::size_t coverage_mismatch = 0;
  std::size_t covered = 0;
  for (std::uint32_t c = 0; c < m.cameras; ++c) {
    std::vector<std::uint8_t> rgb(texels * 3);
    std::vector<std::uint16_t> depth(texels);
    lfr::lf::decode_maps(codec, m.r,
                         std::span(enc.colour)
                             .subspan(c * lfr::lf::colour_map_bytes(codec, m.r),
                                      lfr::lf::colour_map_bytes(codec, m.r)),
                         std::span(enc.depth).subspan(c * lfr::lf::depth_map_bytes(codec, m.r),
                                                      lfr::lf::depth_map_bytes(codec, m.r)),
                         rgb, depth);
    for (std::size_t t = 0; t < texels; ++t) {
      std::uint16_t raw = 0;
      std::memcpy(&raw, m.depth.data() + (c * texels + t) * 2, 2);
      const bool was = raw != lfr::lf::kDepthEmpty;
      const bool is = depth[t] != lfr::lf::kDepthEmpty;
      coverage_mismatch += was != is ? 1 : 0;
      if (was && is) {
        ++covered;
        depth_error += std::abs(double(raw) - double(depth[t])) / lfr::lf::kDepthMaxCode;
        for (std::size_t k = 0; k < 3; ++k) {
          colour_error +=
              std::abs(double(rgb[t * 3 + k]) -
                       double(static_cast<std::uint8_t>(m.rgb[(c * texels + t) * 3 + k])));
        }
      }
    }
  }
  EXPECT_EQ(coverage_mismatch, 0u) << "empty texels are coded exactly in every codec";
  EXPECT_LT(colour_error / double(covered * 3), 4.0);
  // Mean depth error as a fraction of the depth range: 4-bit (dxt3) vs 8-bit (bc4) vs 11-bit
  // (eac) vs 16-bit. EAC's is above its 11 bits' (0.0017 today, bc4's 0.0010): in a block
  // that is part empty, the empty texels reach 2047 only through the clamp, so its steps
  // must span from the surface to the top.
  const double limit = codec == Codec::dxt3       ? 1.0 / 28.0
                       : codec == Codec::bc1_bc4  ? 1.0 / 200.0
                       : codec == Codec::etc2_eac ? 1.0 / 400.0
                                                  : 1e-9;
  EXPECT_LT(depth_error / double(covered), limit);
}

INSTANTIATE_TEST_SUITE_P(Codecs, CodecRoundTrip,
                         ::testing::Values(Codec::raw, Codec::dxt3, Codec::bc1_bc4,
                                           Codec::etc2_eac));

// Blocks of two hues that no brightness step joins (a silhouette's blocks, where the surface's
// edge turns darker and redder than its inside): the differential mode's modifiers move all
// three channels together and cannot hold both; the T and H modes can, in blocks that are part
// empty too (their index 2 transparent). Both hues are exact 4-bit levels, so the two-colour
// modes hold them nearly exactly.
TEST(Etc2Encoder, KeepsTwoHuesInOneBlockWhetherOpaqueOrPartEmpty) {
  constexpr std::uint32_t r = 8;  // four blocks: left two opaque, right two part empty
  const std::array<std::array<int, 3>, 2> hues{{{238, 204, 34}, {136, 34, 17}}};
  std::vector<std::byte> rgb(std::size_t{r} * r * 3);
  std::vector<std::byte> depth(std::size_t{r} * r * 2);
  for (std::uint32_t y = 0; y < r; ++y) {
    for (std::uint32_t x = 0; x < r; ++x) {
      const std::size_t t = std::size_t{y} * r + x;
      const bool empty = x >= 4 && (x + y) % 3 == 0;
      const std::uint16_t code = empty ? lfr::lf::kDepthEmpty : std::uint16_t(20000 + 10 * t);
      std::memcpy(depth.data() + t * 2, &code, 2);
      for (std::size_t k = 0; k < 3; ++k) {
        rgb[t * 3 + k] = static_cast<std::byte>(empty ? 0 : hues[(x + y) % 2][k]);
      }
    }
  }
  const auto enc = lfr::lf::encode_maps(Codec::etc2_eac, r, 1, rgb, depth, 1).value();
  std::vector<std::uint8_t> out(std::size_t{r} * r * 3);
  std::vector<std::uint16_t> codes(std::size_t{r} * r);
  lfr::lf::decode_maps(Codec::etc2_eac, r, enc.colour, enc.depth, out, codes);
  for (std::uint32_t half = 0; half < 2; ++half) {  // opaque blocks, then those part empty
    double error = 0.0;
    int n = 0;
    for (std::uint32_t y = 0; y < r; ++y) {
      for (std::uint32_t x = half * 4; x < half * 4 + 4; ++x) {
        const std::size_t t = std::size_t{y} * r + x;
        ASSERT_EQ(codes[t] == lfr::lf::kDepthEmpty, x >= 4 && (x + y) % 3 == 0) << "coverage";
        if (codes[t] == lfr::lf::kDepthEmpty) {
          continue;
        }
        for (std::size_t k = 0; k < 3; ++k) {
          error += std::abs(double(out[t * 3 + k]) - double(std::to_integer<int>(rgb[t * 3 + k])));
          ++n;
        }
      }
    }
    EXPECT_LT(error / n, 2.0) << (half == 0 ? "opaque blocks" : "blocks part empty");
  }
}

// A block whose used texels all lie in one half (a silhouette's corner): the empty half's base
// must not hold the other's back (the second base lies within -4..3 levels of the first), which
// once decoded a saturated orange as grey (130, 130, 106) in 7 % of the duck's edge blocks.
TEST(Etc2Encoder, KeepsTheColourOfBlocksWithOneHalfEmpty) {
  constexpr std::uint32_t r = 8;
  const std::array<std::array<int, 3>, 4> colours{
      {{255, 126, 0}, {255, 216, 0}, {20, 90, 240}, {250, 250, 250}}};
  std::vector<std::byte> rgb(std::size_t{r} * r * 3);
  std::vector<std::byte> depth(std::size_t{r} * r * 2);
  for (std::uint32_t y = 0; y < r; ++y) {
    for (std::uint32_t x = 0; x < r; ++x) {
      const std::size_t t = std::size_t{y} * r + x;
      const std::uint32_t block = (y / 4) * 2 + x / 4;
      // Block 0: the right half used; 1: the left; 2: the bottom rows; 3: one texel.
      const std::uint32_t bx = x % 4;
      const std::uint32_t by = y % 4;
      const bool used = block == 0   ? bx >= 2
                        : block == 1 ? bx < 2
                        : block == 2 ? by >= 2
                                     : bx == 3 && by == 3;
      const std::uint16_t code = used ? std::uint16_t(20000 + 10 * t) : lfr::lf::kDepthEmpty;
      std::memcpy(depth.data() + t * 2, &code, 2);
      for (std::size_t k = 0; k < 3; ++k) {
        rgb[t * 3 + k] = static_cast<std::byte>(used ? colours[block][k] : 0);
      }
    }
  }
  const auto enc = lfr::lf::encode_maps(Codec::etc2_eac, r, 1, rgb, depth, 1).value();
  std::vector<std::uint8_t> out(std::size_t{r} * r * 3);
  std::vector<std::uint16_t> codes(std::size_t{r} * r);
  lfr::lf::decode_maps(Codec::etc2_eac, r, enc.colour, enc.depth, out, codes);
  for (std::size_t t = 0; t < out.size() / 3; ++t) {
    std::uint16_t raw = 0;
    std::memcpy(&raw, depth.data() + t * 2, 2);
    ASSERT_EQ(codes[t] == lfr::lf::kDepthEmpty, raw == lfr::lf::kDepthEmpty) << "coverage";
    if (raw == lfr::lf::kDepthEmpty) {
      continue;
    }
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(int{out[t * 3 + k]}, std::to_integer<int>(rgb[t * 3 + k]), 6)
          << "texel " << t << " channel " << k;
    }
  }
}

TEST(CodecEncoder, RefusesMapsThatDoNotHoldTheCamerasItIsTold) {
  const Maps m;
  using lfr::lf::Error;
  for (const Codec codec : {Codec::raw, Codec::dxt3, Codec::bc1_bc4, Codec::etc2_eac}) {
    auto short_rgb = std::span<const std::byte>(m.rgb).first(m.rgb.size() - 1);
    EXPECT_EQ(lfr::lf::encode_maps(codec, m.r, m.cameras, short_rgb, m.depth, 1).error(),
              Error::invalid_argument);
    EXPECT_EQ(lfr::lf::encode_maps(codec, m.r, m.cameras + 1, m.rgb, m.depth, 1).error(),
              Error::invalid_argument);
    EXPECT_EQ(lfr::lf::encode_maps(codec, m.r + 1, m.cameras, m.rgb, m.depth, 1).error(),
              Error::invalid_argument);
    EXPECT_EQ(lfr::lf::encode_maps(codec, 0, 0, {}, {}, 1).error(), Error::invalid_argument);
  }
}

// Encoding on two threads gives the blocks one thread gives, and reports its progress on the
// caller's thread up to every camera.
TEST(CodecEncoder, ThreadsGiveTheSameBlocksAndProgressComesToEveryCamera) {
  const Maps m;
  for (const Codec codec : {Codec::raw, Codec::etc2_eac}) {
    std::vector<std::uint32_t> counts;
    bool elsewhere = false;
    const auto caller = std::this_thread::get_id();
    const auto two = lfr::lf::encode_maps(codec, m.r, m.cameras, m.rgb, m.depth, 2,
                                          [&](std::uint32_t done, std::uint32_t total) {
                                            elsewhere = elsewhere ||
                                                        std::this_thread::get_id() != caller ||
                                                        total != m.cameras;
                                            counts.push_back(done);
                                          })
                         .value();
    const auto one = lfr::lf::encode_maps(codec, m.r, m.cameras, m.rgb, m.depth, 1).value();
    EXPECT_EQ(one.colour, two.colour) << lfr::lf::name(codec);
    EXPECT_EQ(one.depth, two.depth);
    EXPECT_FALSE(elsewhere);
    ASSERT_FALSE(counts.empty());
    EXPECT_EQ(counts.back(), m.cameras);
    EXPECT_TRUE(std::is_sorted(counts.begin(), counts.end()));
  }
}

TEST(CodecFile, EncodedLightFieldsLoadAndRender) {
  const Maps m;
  for (Codec codec : {Codec::dxt3, Codec::bc1_bc4, Codec::etc2_eac}) {
    lfr::lf::LightFieldInfo info;
    info.level = 0;
    info.cameras = 12;
    info.resolution = m.r;
    info.codec = codec;
    info.max_angle = 0.6f;
    info.camera_radius = 0.4f;
    info.object_radius = 0.2f;
    info.depth_near = 0.2f;
    info.depth_far = 0.6f;
    const auto enc = lfr::lf::encode_maps(codec, m.r, m.cameras, m.rgb, m.depth, 1).value();
    const std::string bytes = lfr::lf::serialise_light_field(info, enc.colour, enc.depth).value();
    const auto file = lfr::lf::LightFieldFile::parse(
                          std::as_bytes(std::span<const char>(bytes.data(), bytes.size())))
                          .value();
    EXPECT_EQ(file.info().codec, codec);
    EXPECT_EQ(file.colour().size() + file.depth().size(), std::size_t{12} * m.r * m.r)
        << "one byte per texel";
    EXPECT_TRUE(lfr::lf::CpuRenderer::create(file).has_value());
  }
}

TEST(Codec, NamesRoundTrip) {
  for (Codec c : {Codec::raw, Codec::dxt3, Codec::bc1_bc4, Codec::etc2_eac}) {
    EXPECT_EQ(lfr::from_name<lfr::lf::Codec>(lfr::lf::name(c)), c);
  }
  EXPECT_FALSE(lfr::from_name<lfr::lf::Codec>("etc2").has_value());
}

}  // namespace
