// A light field prepared once for every renderer: raw maps read in place, block codecs
// decoded once, and renderers made from one preparation render what renderers made from the
// file do.
#include "lfr/lf/render/prepared_light_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <vector>

#include <glm/common.hpp>
#include <glm/matrix.hpp>

#include "lfr/lf/geometry/camera_frame.hpp"
#include "lfr/lf/storage/codec.hpp"

#include "lfr/lf/offline/codec_encoder.hpp"
#include "lfr/lf/render/cpu_renderer.hpp"
#include "lfr/lf/render/depth_pyramid.hpp"
#include "mesh_support.hpp"

namespace {

using lfr::lf::Codec;
using lfr::lf::CpuRenderer;
using lfr::lf::PreparedLightField;
using lfr::lf::RenderMode;

const lfr::lf::Mesh& sphere() {
  static const lfr::lf::Mesh mesh = lfr::testing::sphere_mesh({0.0f, 0.01f, 0.0f}, 0.1f, 4);
  return mesh;
}

TEST(PreparedLightField, RefusesSettingsOutOfRange) {
  const auto lf = lfr::testing::acquire_file(sphere(), 1, 32);
  for (const auto& bad : {lfr::lf::RenderSettings{0.0f, 1.0f / 64.0f, 2.0f, 1},
                          lfr::lf::RenderSettings{1.0f / 128.0f, -1.0f, 2.0f, 1},
                          lfr::lf::RenderSettings{1.0f / 128.0f, 1.0f / 64.0f, 0.5f, 1},
                          lfr::lf::RenderSettings{1.0f / 128.0f, 1.0f / 64.0f, 2.0f, 0},
                          lfr::lf::RenderSettings{1.0f / 128.0f, 1.0f / 64.0f, 2.0f, 257}}) {
    EXPECT_EQ(PreparedLightField::create(lf->file(), bad).error(),
              lfr::lf::Error::invalid_argument);
  }
  EXPECT_EQ(CpuRenderer::create(nullptr).error(), lfr::lf::Error::invalid_argument);
}

TEST(PreparedLightField, UsesRawMapsInPlace) {
  const auto lf = lfr::testing::acquire_file(sphere(), 1, 32);
  const auto prepared = PreparedLightField::create(lf->file()).value();
  EXPECT_TRUE(prepared->in_place());
  EXPECT_EQ(static_cast<const void*>(prepared->colour()), lf->file().colour().data());
  EXPECT_EQ(static_cast<const void*>(prepared->depth()), lf->file().depth().data());
  EXPECT_EQ(prepared->depth_map(3).data(), prepared->depth() + 3 * 32 * 32);
  EXPECT_EQ(prepared->colour_map(3).size(), std::size_t{32} * 32 * 3);
}

// The bounds every renderer clips rays to, found by testing pyramid cells before their
// texels: they must be what unprojecting every texel gives (the brute force, here), at a
// resolution whose last cells are cut short too, and hold the sphere the maps were made of.
TEST(PreparedLightField, SurfaceBoundsAreExactlyEveryObjectTexelsPoints) {
  const glm::vec3 centre(0.0f, 0.01f, 0.0f);
  for (const std::uint32_t res : {36u, 64u}) {
    const auto lf = lfr::testing::acquire_file(sphere(), 2, res);
    const auto prepared = PreparedLightField::create(lf->file()).value();
    const lfr::lf::LightFieldInfo& info = lf->file().info();
    const float scale =
        (info.depth_far - info.depth_near) / static_cast<float>(lfr::lf::kDepthMaxCode);
    glm::vec3 lo(INFINITY);
    glm::vec3 hi(-INFINITY);
    for (std::uint32_t cam = 0; cam < info.cameras; ++cam) {
      const lfr::lf::CameraFrame c = lfr::lf::make_camera_frame(prepared->sphere().vertices()[cam],
                                                                info.centre, info.camera_radius);
      const auto codes = prepared->depth_map(cam);
      for (std::uint32_t t = 0; t < res * res; ++t) {
        if (codes[t] == lfr::lf::kDepthEmpty) {
          continue;
        }
        const glm::vec2 uv((static_cast<float>(t % res) + 0.5f) / static_cast<float>(res),
                           (static_cast<float>(t / res) + 0.5f) / static_cast<float>(res));
        const float d = info.depth_near + static_cast<float>(codes[t]) * scale;
        const glm::vec3 p =
            c.position + d * (glm::transpose(c.to_camera) * prepared->map().to_direction(uv));
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
    }
    const lfr::lf::Bounds b = prepared->surface_bounds();
    ASSERT_FALSE(b.empty()) << res;
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(b.min[a], lo[a], 1e-6f) << res << " axis " << a;
      EXPECT_NEAR(b.max[a], hi[a], 1e-6f) << res << " axis " << a;
      // The sphere (radius 0.1) to within its tessellation and a depth code.
      EXPECT_NEAR(b.min[a], centre[a] - 0.1f, 2e-3f) << res << " axis " << a;
      EXPECT_NEAR(b.max[a], centre[a] + 0.1f, 2e-3f) << res << " axis " << a;
    }
  }
}

class PreparedCodec : public ::testing::TestWithParam<Codec> {};

TEST_P(PreparedCodec, RenderersSharingOnePreparationRenderWhatTheFilesOwnDo) {
  if (!lfr::lf::can_encode(GetParam())) {
    // A build without libsquish (the cross-compiled one) says so instead of encoding.
    const std::vector<std::byte> rgb(std::size_t{12} * 32 * 32 * 3);
    const std::vector<std::byte> depth(std::size_t{12} * 32 * 32 * 2);
    EXPECT_EQ(lfr::lf::encode_maps(GetParam(), 32, 12, rgb, depth, 1).error(),
              lfr::lf::Error::unsupported_codec);
    GTEST_SKIP() << "this build has no " << lfr::lf::name(GetParam()) << " encoder";
  }
  const auto lf = lfr::testing::acquire_file(sphere(), 2, 32, GetParam());
  const auto prepared = PreparedLightField::create(lf->file()).value();
  EXPECT_EQ(prepared->in_place(), GetParam() == Codec::raw);
  const auto first = CpuRenderer::create(prepared).value();
  const auto second = CpuRenderer::create(prepared).value();
  EXPECT_EQ(prepared.use_count(), 3) << "both renderers hold the one preparation";
  const auto own = CpuRenderer::create(lf->file()).value();
  const auto& info = lf->file().info();
  const lfr::lf::Pose pose = lfr::lf::Pose::look_at(
      info.centre + glm::vec3(0.0f, 0.0f, -2.0f * info.camera_radius), info.centre, {0, 1, 0});
  const lfr::lf::Intrinsics k{60.0f, 60.0f, 24.0f, 20.0f, 48, 40};
  for (const RenderMode mode : lfr::lf::kAllRenderModes) {
    lfr::testing::Image a(k.pixels());
    lfr::testing::Image b(k.pixels());
    lfr::testing::Image c(k.pixels());
    ASSERT_TRUE(first.render(k, pose, mode, a.buffers()));
    ASSERT_TRUE(second.render(k, pose, mode, b.buffers()));
    ASSERT_TRUE(own.render(k, pose, mode, c.buffers()));
    EXPECT_EQ(a.rgb, c.rgb) << lfr::lf::name(mode);
    EXPECT_EQ(a.mask, c.mask);
    EXPECT_EQ(b.rgb, c.rgb);
    std::size_t covered = 0;
    for (const auto m : a.mask) {
      covered += m != 0 ? 1 : 0;
    }
    EXPECT_GT(covered, 200u) << "the view shows the object";
  }
}

// Decoding camera by camera on worker threads gives the maps one thread gives, byte for byte;
// a depth_only preparation the same depth and no colour (raw keeps its colour, in place), and
// no CPU renderer can be made from it.
TEST_P(PreparedCodec, DecodesTheSameMapsOnThreadsAndDepthAlone) {
  if (!lfr::lf::can_encode(GetParam())) {
    GTEST_SKIP() << "this build has no " << lfr::lf::name(GetParam()) << " encoder";
  }
  const auto lf = lfr::testing::acquire_file(sphere(), 2, 32, GetParam());
  const std::uint32_t cameras = lf->file().info().cameras;
  const std::size_t texels = std::size_t{32} * 32 * cameras;
  const auto one = PreparedLightField::create(lf->file()).value();
  lfr::lf::RenderSettings threaded;
  threaded.threads = 2;
  const auto two = PreparedLightField::create(lf->file(), threaded).value();
  lfr::lf::RenderSettings no_warp;
  no_warp.warp = false;
  const auto depth_only =
      PreparedLightField::create(lf->file(), no_warp, lfr::lf::PreparedMaps::depth_only).value();
  const auto bytes = [](const auto* p, std::size_t n) { return std::vector(p, p + n); };
  EXPECT_EQ(bytes(one->colour(), texels * 3), bytes(two->colour(), texels * 3));
  EXPECT_EQ(bytes(one->depth(), texels), bytes(two->depth(), texels));
  EXPECT_EQ(bytes(one->depth(), texels), bytes(depth_only->depth(), texels));
  if (GetParam() == Codec::raw) {
    EXPECT_TRUE(depth_only->has_colour());
    EXPECT_TRUE(depth_only->in_place());
  } else {
    EXPECT_FALSE(depth_only->has_colour());
    EXPECT_FALSE(depth_only->in_place());
    EXPECT_TRUE(depth_only->colour_map(1).empty());
    EXPECT_EQ(CpuRenderer::create(depth_only).error(), lfr::lf::Error::invalid_argument);
  }
}

// The pyramid and the surface's box are made camera by camera (a block codec's maps decoded
// one at a time into a scratch map where they stay blocks): however the maps are kept and on
// however many threads, they are what the whole decoded depth gives at once.
TEST_P(PreparedCodec, MakesTheSamePyramidAndBoxHoweverItsMapsAreKept) {
  if (!lfr::lf::can_encode(GetParam())) {
    GTEST_SKIP() << "this build has no " << lfr::lf::name(GetParam()) << " encoder";
  }
  const auto lf = lfr::testing::acquire_file(sphere(), 2, 32, GetParam());
  const lfr::lf::LightFieldInfo& info = lf->file().info();
  const auto whole = PreparedLightField::create(lf->file()).value();
  const auto reference =
      lfr::lf::DepthPyramid::create(
          std::span(whole->depth(), std::size_t{info.resolution} * info.resolution * info.cameras),
          info.resolution, info.cameras)
          .value();
  const bool blocks = GetParam() == Codec::bc1_bc4 || GetParam() == Codec::etc2_eac;
  for (const auto maps : {lfr::lf::PreparedMaps::colour_and_depth,
                          lfr::lf::PreparedMaps::depth_only, lfr::lf::PreparedMaps::blocks}) {
    for (const unsigned threads : {1u, 3u}) {
      lfr::lf::RenderSettings s;
      s.threads = threads;
      s.warp = maps != lfr::lf::PreparedMaps::depth_only;
      const auto p = PreparedLightField::create(lf->file(), s, maps).value();
      EXPECT_EQ(p->blocks(), blocks && maps == lfr::lf::PreparedMaps::blocks);
      const lfr::lf::DepthPyramid& got = p->pyramid();
      ASSERT_EQ(got.level_count(), reference.level_count());
      for (std::uint32_t cam = 0; cam < info.cameras; ++cam) {
        for (std::size_t l = 0; l < got.level_count(); ++l) {
          for (std::uint32_t cy = 0; cy < got.level_cells(l); ++cy) {
            for (std::uint32_t cx = 0; cx < got.level_cells(l); ++cx) {
              const auto a = got.cell(cam, l, cx, cy);
              const auto b = reference.cell(cam, l, cx, cy);
              ASSERT_TRUE(a.min == b.min && a.max == b.max)
                  << "camera " << cam << " level " << l << " cell " << cx << ", " << cy;
            }
          }
        }
      }
      // (The one-thread decoded preparation's box is every object texel's points: the test
      // SurfaceBoundsAreExactlyEveryObjectTexelsPoints.)
      const lfr::lf::Bounds box = p->surface_bounds();
      const lfr::lf::Bounds want = whole->surface_bounds();
      ASSERT_FALSE(want.empty());
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(box.min[a], want.min[a]) << threads << " threads, axis " << a;
        EXPECT_EQ(box.max[a], want.max[a]) << threads << " threads, axis " << a;
      }
    }
  }
}

// bc1_bc4 kept as the file's blocks holds no decoded copy (1 byte a texel in memory) and the
// CPU renders from it what it renders from the decoded maps, to the last bit, in every mode
// (the warp decodes the depth of the cameras it warps as it renders); other codecs are decoded.
TEST_P(PreparedCodec, KeepsItsBlocksAndRendersWhatTheDecodedMapsRender) {
  if (!lfr::lf::can_encode(GetParam())) {
    GTEST_SKIP() << "this build has no " << lfr::lf::name(GetParam()) << " encoder";
  }
  const auto lf = lfr::testing::acquire_file(sphere(), 2, 32, GetParam());
  lfr::lf::RenderSettings no_warp;
  no_warp.warp = false;
  EXPECT_EQ(CpuRenderer::maps_needed(no_warp), lfr::lf::PreparedMaps::blocks);
  EXPECT_EQ(CpuRenderer::maps_needed({}), lfr::lf::PreparedMaps::blocks);
  const auto blocks =
      PreparedLightField::create(lf->file(), {}, lfr::lf::PreparedMaps::blocks).value();
  const auto decoded = PreparedLightField::create(lf->file()).value();
  const bool kept = GetParam() == Codec::bc1_bc4 || GetParam() == Codec::etc2_eac;
  EXPECT_EQ(blocks->blocks(), kept);
  if (kept) {
    EXPECT_EQ(blocks->colour(), nullptr);
    EXPECT_EQ(blocks->depth(), nullptr);
    EXPECT_TRUE(blocks->in_place());
    EXPECT_EQ(blocks->depth_blocks(), lf->file().depth().data());
    EXPECT_TRUE(blocks->depth_map(0).empty());
  }
  for (std::size_t a = 0; a < 3; ++a) {
    EXPECT_EQ(blocks->surface_bounds().min[a], decoded->surface_bounds().min[a]);
    EXPECT_EQ(blocks->surface_bounds().max[a], decoded->surface_bounds().max[a]);
  }
  const auto from_blocks = CpuRenderer::create(blocks).value();
  const auto from_decoded = CpuRenderer::create(decoded).value();
  const auto& info = lf->file().info();
  const lfr::lf::Intrinsics k{60.0f, 60.0f, 24.0f, 20.0f, 48, 40};
  // From afar (coarser levels of the warp), and so near that it warps the finest.
  for (const glm::vec3 at : {glm::vec3(0.0f, 0.0f, -2.0f), glm::vec3(1.2f, -0.6f, 1.1f),
                             glm::vec3(0.0f, 0.0f, -0.9f), glm::vec3(0.3f, 2.5f, 0.4f)}) {
    const lfr::lf::Pose pose =
        lfr::lf::Pose::look_at(info.centre + at * info.camera_radius, info.centre, {0, 1, 0});
    for (const RenderMode mode :
         {RenderMode::naive, RenderMode::paper, RenderMode::fast, RenderMode::warp}) {
      lfr::testing::Image a(k.pixels());
      lfr::testing::Image b(k.pixels());
      ASSERT_TRUE(from_blocks.render(k, pose, mode, a.buffers()));
      ASSERT_TRUE(from_decoded.render(k, pose, mode, b.buffers()));
      EXPECT_EQ(a.rgb, b.rgb) << lfr::lf::name(mode);
      EXPECT_EQ(a.depth, b.depth) << lfr::lf::name(mode);
      EXPECT_EQ(a.mask, b.mask) << lfr::lf::name(mode);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Codecs, PreparedCodec, ::testing::ValuesIn(lfr::lf::kAllCodecs),
                         [](const auto& p) { return std::string(lfr::lf::name(p.param)); });

}  // namespace
