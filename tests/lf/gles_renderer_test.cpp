// The GLES renderer against the CPU reference (on llvmpipe in CI): the same view in every
// mode (the forward warp too) agrees within the bounds (mean absolute colour difference <=
// 2/255 over the covered pixels, coverage IoU >= 0.99, depth within 1 % of the object radius);
// batched comparison on the GPU gives the CPU's dissimilarities; capacity, arguments and threads
// are checked.
#include "lfr/lf/gles/gles_renderer.hpp"

#include <GLES3/gl3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "lfr/lf/offline/codec_encoder.hpp"
#include "lfr/lf/render/cpu_renderer.hpp"
#include "lfr/lf/render/view_comparison.hpp"
#include "lfr/lf/storage/etc_texels.hpp"
#include "lfr/platform/byte_order.hpp"
#include "lfr/testing/gl_fixture.hpp"
#include "lfr/testing/gl_required.hpp"
#include "mesh_support.hpp"
#include "view_parity.hpp"

namespace {

using lfr::lf::CpuRenderer;
using lfr::lf::EglContext;
using lfr::lf::Error;
using lfr::lf::GlesRenderer;
using lfr::lf::Intrinsics;
using lfr::lf::Pose;
using lfr::lf::RenderMode;
using lfr::testing::Image;

// Two spheres, one partly behind the other (occlusion, silhouettes, ghosting), coloured by
// direction.
lfr::lf::Mesh two_spheres() {
  auto mesh = lfr::testing::sphere_mesh({0.0f, 0.0f, 0.0f}, 0.08f, 4);
  lfr::testing::append_mesh(mesh, lfr::testing::sphere_mesh({0.05f, -0.03f, 0.07f}, 0.04f, 3));
  return mesh;
}

const lfr::testing::MeshLightField& fixture() {
  static const lfr::testing::MeshLightField f(two_spheres(), 2, 64);
  return f;
}

const Intrinsics kView{110.0f, 110.0f, 48.0f, 40.0f, 96, 80};

// The last from inside the bounding sphere (the proxy's far side must still be drawn).
std::array<Pose, 4> views() {
  const glm::vec3 c = fixture().file.info().centre;
  const float r = fixture().file.info().object_radius;
  return {Pose::look_at(c + glm::vec3(0.0f, 0.0f, -0.45f), c, {0, 1, 0}),
          Pose::look_at(c + glm::vec3(0.3f, -0.2f, 0.25f), c, {0, 1, 0}),
          Pose::look_at(c + glm::vec3(-0.2f, 0.35f, -0.2f), c, {0, 0, 1}),
          Pose::look_at(c + glm::vec3(-0.9f * r, 0.0f, 0.0f), c, {0, 1, 0})};
}

class GlesParity : public ::testing::TestWithParam<RenderMode> {};

TEST_P(GlesParity, RendersWhatTheCpuRenders) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto& f = fixture();
  auto gles = GlesRenderer::create(*gl.context, f.file);
  ASSERT_TRUE(gles) << lfr::lf::message(gles.error().error) << " " << gles.error().stage << ": "
                    << gles.error().log;
  const auto cpu = CpuRenderer::create(f.file).value();
  for (const Pose& pose : views()) {
    Image a(kView.pixels());
    Image b(kView.pixels());
    ASSERT_TRUE(cpu.render(kView, pose, GetParam(), a.buffers()));
    ASSERT_TRUE(gles->render(kView, pose, GetParam(), b.buffers()));
    const auto p = lfr::testing::view_parity(a, b);
    EXPECT_GT(p.covered, 500u) << "the view shows the object";
    EXPECT_LE(p.mean_abs_colour, 2.0 / 255.0);
    EXPECT_GE(p.iou, 0.99);
    EXPECT_LE(p.mean_depth_error, 0.01 * f.file.info().object_radius);
    // The warps' tails differ where an occluder's edge was warped over a pixel and is not
    // confirmed there: the CPU confirms the surface behind that it warped too (two per camera),
    // GLES (one warped surface per pixel) searches on from the edge; on the view across the two
    // spheres they show different surfaces on about 1 % of the pixels.
    EXPECT_LE(p.depth_error_p99,
              (GetParam() == RenderMode::warp ? 0.25 : 0.01) * f.file.info().object_radius);
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, GlesParity,
                         ::testing::Values(RenderMode::naive, RenderMode::paper, RenderMode::fast,
                                           RenderMode::warp),
                         [](const auto& param) { return std::string(lfr::lf::name(param.param)); });

// Two renderers of one light field render the same images to the bit, in every mode, on
// every view (each showing the object).
void expect_the_same_images(GlesRenderer& a_renderer, GlesRenderer& b_renderer) {
  for (const RenderMode mode : lfr::lf::kAllRenderModes) {
    for (const Pose& pose : views()) {
      Image a(kView.pixels());
      Image b(kView.pixels());
      ASSERT_TRUE(a_renderer.render(kView, pose, mode, a.buffers()));
      ASSERT_TRUE(b_renderer.render(kView, pose, mode, b.buffers()));
      EXPECT_GT(std::count(a.mask.begin(), a.mask.end(), std::uint8_t{255}), 500)
          << lfr::lf::name(mode);
      EXPECT_EQ(a.mask, b.mask) << lfr::lf::name(mode);
      EXPECT_EQ(a.rgb, b.rgb) << lfr::lf::name(mode);
      EXPECT_EQ(a.depth, b.depth) << lfr::lf::name(mode);
    }
  }
}

// Maps tiled several to an array layer (as they are where the driver has fewer layers than
// the light field has cameras) render the same images to the bit as maps a layer each, in
// every mode: the colour (decoded, the driver's blocks, or ETC2 decoded in the shader), the
// depth (codes or blocks) and the pyramid all found in their tiles (4 x 4 a layer: 162 maps
// in 11 layers, the last holding two).
void expect_tiled_maps_render_as_untiled(const lfr::lf::EglContext& context,
                                         const lfr::lf::LightFieldFile& file,
                                         lfr::lf::GlesRendererOptions options) {
  auto untiled = GlesRenderer::create(context, file, {}, options);
  ASSERT_TRUE(untiled) << lfr::lf::message(untiled.error().error) << " " << untiled.error().log;
  ASSERT_EQ(untiled->maps_per_layer(), 1u);
  ASSERT_EQ(file.info().cameras, 162u);
  options.max_map_layers = 11;  // 3 x 3 a layer would take 18
  auto tiled = GlesRenderer::create(context, file, {}, options);
  ASSERT_TRUE(tiled) << lfr::lf::message(tiled.error().error) << " " << tiled.error().log;
  EXPECT_EQ(tiled->maps_per_layer(), 16u);
  expect_the_same_images(*untiled, *tiled);
}

TEST(GlesRenderer, TilesMapsSeveralToALayerAndRendersTheSameImages) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  std::vector<lfr::lf::Codec> codecs{lfr::lf::Codec::raw, lfr::lf::Codec::etc2_eac};
  if (lfr::lf::can_encode(lfr::lf::Codec::bc1_bc4)) {
    codecs.push_back(lfr::lf::Codec::bc1_bc4);
  }
  for (const lfr::lf::Codec codec : codecs) {
    SCOPED_TRACE(lfr::lf::name(codec));
    const auto lf = lfr::testing::acquire_file(two_spheres(), 2, 64, codec);
    expect_tiled_maps_render_as_untiled(*gl.context, lf->file(), {});
    if (codec == lfr::lf::Codec::etc2_eac) {
      lfr::lf::GlesRendererOptions in_shader;
      in_shader.colour_blocks_in_shader = true;
      expect_tiled_maps_render_as_untiled(*gl.context, lf->file(), in_shader);
    }
  }
}

// A light field of more cameras than the driver has array layers (2562 against llvmpipe's,
// NVIDIA's and most embedded GPUs' 2048) loads, and renders as the CPU does.
TEST(GlesRenderer, LoadsMoreCamerasThanTheDriverHasLayersAndRendersThemAsTheCpuDoes) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto lf = lfr::testing::acquire_file(two_spheres(), 4, 32, lfr::lf::Codec::raw);
  const lfr::lf::LightFieldFile& file = lf->file();
  ASSERT_EQ(file.info().cameras, 2562u);
  GLint max_layers = 0;
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &max_layers);
  auto gles = GlesRenderer::create(*gl.context, file);
  ASSERT_TRUE(gles) << lfr::lf::message(gles.error().error) << " " << gles.error().log;
  const std::uint32_t tiles = gles->maps_per_layer();
  EXPECT_EQ(tiles == 1, std::cmp_greater_equal(max_layers, 2562));
  EXPECT_LE((2562 + tiles - 1) / tiles, static_cast<std::uint32_t>(max_layers));
  const auto cpu = CpuRenderer::create(file).value();
  for (const RenderMode mode : lfr::lf::kAllRenderModes) {
    for (const Pose& pose : views()) {
      Image a(kView.pixels());
      Image b(kView.pixels());
      ASSERT_TRUE(cpu.render(kView, pose, mode, a.buffers()));
      ASSERT_TRUE(gles->render(kView, pose, mode, b.buffers()));
      const auto p = lfr::testing::view_parity(a, b);
      EXPECT_GT(p.covered, 500u);
      EXPECT_LE(p.mean_abs_colour, 2.0 / 255.0) << lfr::lf::name(mode);
      EXPECT_GE(p.iou, 0.99) << lfr::lf::name(mode);
      EXPECT_LE(p.mean_depth_error, 0.01 * file.info().object_radius) << lfr::lf::name(mode);
    }
  }
}

// Depth kept in its blocks on the GPU (an RG32UI texel a block, decoded in the shader: a
// quarter of the codes' memory) gives the codes the CPU decodes, to the last bit: every mode
// renders what the decoded codes render, and the view shows what the CPU renders from the same
// file.
void expect_blocks_render_as_the_decoded_codes(const lfr::lf::EglContext& context,
                                               const lfr::lf::LightFieldFile& file) {
  lfr::lf::GlesRendererOptions codes;
  codes.depth_blocks = false;
  auto native = GlesRenderer::create(context, file);
  auto decoded = GlesRenderer::create(context, file, {}, codes);
  ASSERT_TRUE(native && decoded);
  EXPECT_TRUE(native->samples_depth_natively());
  EXPECT_FALSE(decoded->samples_depth_natively());
  const auto cpu = CpuRenderer::create(file).value();
  for (const RenderMode mode : lfr::lf::kAllRenderModes) {
    for (const Pose& pose : views()) {
      Image a(kView.pixels());
      Image b(kView.pixels());
      Image c(kView.pixels());
      ASSERT_TRUE(native->render(kView, pose, mode, a.buffers()));
      ASSERT_TRUE(decoded->render(kView, pose, mode, b.buffers()));
      EXPECT_EQ(a.mask, b.mask) << lfr::lf::name(mode);
      EXPECT_EQ(a.rgb, b.rgb) << lfr::lf::name(mode);
      EXPECT_EQ(a.depth, b.depth) << lfr::lf::name(mode);
      ASSERT_TRUE(cpu.render(kView, pose, mode, c.buffers()));
      const auto p = lfr::testing::view_parity(c, a);
      EXPECT_GT(p.covered, 500u);
      EXPECT_LE(p.mean_abs_colour, 2.0 / 255.0) << lfr::lf::name(mode);
      EXPECT_GE(p.iou, 0.99) << lfr::lf::name(mode);
      EXPECT_LE(p.mean_depth_error, 0.01 * file.info().object_radius) << lfr::lf::name(mode);
    }
  }
}

// bc1_bc4's BC4 blocks, both of whose palettes are read: six values between the endpoints
// (a0 > a1), and four with 0 and 255 (the empty code) beside them. The pyramid's finest
// cells come from the blocks (bc4_bounds), not uploaded.
TEST(GlesRenderer, SamplesBc4DepthBlocksAsTheDecodedCodes) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  if (!lfr::lf::can_encode(lfr::lf::Codec::bc1_bc4)) {
    GTEST_SKIP() << "this build has no bc1_bc4 encoder";
  }
  const auto lf = lfr::testing::acquire_file(two_spheres(), 2, 64, lfr::lf::Codec::bc1_bc4);
  std::array<std::size_t, 2> palettes{};
  const auto depth_blocks = lf->file().depth();
  for (std::size_t b = 0; b + 8 <= depth_blocks.size(); b += 8) {
    if (depth_blocks[b] != depth_blocks[b + 1]) {  // not one value
      ++palettes[depth_blocks[b] > depth_blocks[b + 1] ? 0 : 1];
    }
  }
  EXPECT_GT(palettes[0], 1000u);
  EXPECT_GT(palettes[1], 1000u) << palettes[0];
  expect_blocks_render_as_the_decoded_codes(*gl.context, lf->file());
}

// etc2_eac's EAC R11 blocks, their coverage the ETC2 colour's punch-through alpha sampled as
// stored; blocks of the finest multiplier (0: steps of 1) and coarser ones are both read.
TEST(GlesRenderer, SamplesEacDepthBlocksAsTheDecodedCodes) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto lf = lfr::testing::acquire_file(two_spheres(), 2, 64, lfr::lf::Codec::etc2_eac);
  std::array<std::size_t, 2> multipliers{};  // 0, others
  const auto depth_blocks = lf->file().depth();
  for (std::size_t b = 0; b + 8 <= depth_blocks.size(); b += 8) {
    ++multipliers[(std::to_integer<unsigned>(depth_blocks[b + 1]) >> 4) == 0 ? 0 : 1];
  }
  EXPECT_GT(multipliers[0], 100u) << multipliers[1];
  EXPECT_GT(multipliers[1], 100u) << multipliers[0];
  expect_blocks_render_as_the_decoded_codes(*gl.context, lf->file());
}

// etc2_eac's ETC2 colour blocks decoded in the shader (GlesRendererOptions::
// colour_blocks_in_shader, integer texels) against the driver's own ETC2 sampling, which
// EtcBlocksOnGl checks exactly against lfr's decoder: the same images to the bit, in every
// mode (the pyramid's finest cells then come from the EAC blocks too). The light field holds
// blocks of every ETC2 mode, opaque and not, so that a misread field shows.
TEST(GlesRenderer, DecodesEtc2ColourBlocksInTheShaderAsTheDriverSamplesThem) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto lf = lfr::testing::acquire_file(two_spheres(), 2, 64, lfr::lf::Codec::etc2_eac);
  std::array<std::size_t, 4> modes{};  // differential, T, H, planar
  std::array<std::size_t, 2> opacity{};
  const auto colour_blocks = lf->file().colour();
  for (std::size_t b = 0; b + 8 <= colour_blocks.size(); b += 8) {
    const lfr::lf::etc::Header h = lfr::lf::etc::header(lfr::get_be64(colour_blocks.data() + b));
    ++modes[static_cast<std::size_t>(h.mode)];
    ++opacity[h.opaque ? 1 : 0];
  }
  for (const std::size_t n : modes) {
    EXPECT_GT(n, 20u) << modes[0] << " " << modes[1] << " " << modes[2] << " " << modes[3];
  }
  EXPECT_GT(opacity[0], 100u);
  lfr::lf::GlesRendererOptions in_shader;
  in_shader.colour_blocks_in_shader = true;
  auto driver = GlesRenderer::create(*gl.context, lf->file());
  auto shader = GlesRenderer::create(*gl.context, lf->file(), {}, in_shader);
  ASSERT_TRUE(driver && shader);
  EXPECT_TRUE(shader->samples_codec_natively());
  EXPECT_TRUE(shader->samples_depth_natively());
  expect_the_same_images(*driver, *shader);
}

// robust_score()'s sums from two renderers whose images differ by the parity bounds: per
// pixel they agree to about those, and so do the terms.
// `depth_slack` widens the depth terms' bounds (the warps, whose tails differ: GlesParity).
void expect_robust_sums_agree(const lfr::lf::Dissimilarity& g, const lfr::lf::Dissimilarity& c,
                              double depth_slack = 1.0) {
  const double n = static_cast<double>(std::max<std::uint64_t>(c.covered, 1));
  const auto count = [](std::uint64_t v) { return static_cast<double>(v); };
  EXPECT_NEAR(count(g.covered), count(c.covered), 0.01 * n);
  EXPECT_NEAR(count(g.correlated), count(c.correlated), 0.01 * n);
  EXPECT_NEAR(count(g.only_rendered), count(c.only_rendered), 0.01 * n);
  EXPECT_NEAR(count(g.only_observed), count(c.only_observed), 0.01 * n);
  EXPECT_NEAR(g.sum_r / n, c.sum_r / n, 0.01);
  EXPECT_NEAR(g.sum_o / n, c.sum_o / n, 0.01);
  EXPECT_NEAR(g.sum_rr / n, c.sum_rr / n, 0.01);
  EXPECT_NEAR(g.sum_oo / n, c.sum_oo / n, 0.01);
  EXPECT_NEAR(g.sum_ro / n, c.sum_ro / n, 0.01);
  EXPECT_NEAR(g.depth_robust / n, c.depth_robust / n, depth_slack * 0.01 * 4e-4);
  EXPECT_NEAR(g.appearance_term(), c.appearance_term(), 0.02);
  EXPECT_NEAR(g.silhouette_term(), c.silhouette_term(), 0.01);
  EXPECT_NEAR(g.depth_term(), c.depth_term(), depth_slack * 0.01);
}

TEST(GlesRenderer, ComparesABatchOnTheGpuAsTheCpuDoes) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto& f = fixture();
  auto gles = GlesRenderer::create(*gl.context, f.file).value();
  const auto cpu = CpuRenderer::create(f.file).value();
  // The observed image: the first view, rendered by the CPU, with depth and a mask.
  const auto v = views();
  Image observed(kView.pixels());
  ASSERT_TRUE(cpu.render(kView, v[0], RenderMode::fast, observed.buffers()));
  std::vector<Pose> candidates;
  for (int i = 0; i < 6; ++i) {
    Pose p = v[0];
    p.translation += glm::vec3(0.004f * static_cast<float>(i), -0.002f * static_cast<float>(i),
                               0.003f * static_cast<float>(i));
    candidates.push_back(p);
  }
  candidates.push_back(v[1]);
  for (const RenderMode mode : {RenderMode::fast, RenderMode::warp}) {
    for (const bool with_depth : {false, true}) {
      for (const bool with_mask : {false, true}) {
        lfr::lf::ObservedImage o{observed.rgb, {}, {}};
        if (with_depth) {
          o.depth = observed.depth;
        }
        if (with_mask) {
          o.mask = observed.mask;
        }
        std::vector<lfr::lf::Dissimilarity> on_cpu(candidates.size());
        std::vector<lfr::lf::Dissimilarity> on_gpu(candidates.size());
        Image scratch(kView.pixels());
        ASSERT_TRUE(cpu.render_and_compare(kView, candidates, mode, o, scratch.buffers(), on_cpu));
        ASSERT_TRUE(gles.render_and_compare(kView, candidates, mode, o, on_gpu));
        for (std::size_t i = 0; i < candidates.size(); ++i) {
          SCOPED_TRACE(testing::Message() << lfr::lf::name(mode) << " candidate " << i << " depth "
                                          << with_depth << " mask " << with_mask);
          const auto& c = on_cpu[i];
          const auto& g = on_gpu[i];
          // The images differ by the parity bounds, so the sums agree to about that.
          const double n = static_cast<double>(std::max<std::uint64_t>(c.pixels, 1));
          EXPECT_NEAR(static_cast<double>(g.pixels), static_cast<double>(c.pixels), 0.01 * n);
          EXPECT_NEAR(g.intensity_ssd / n, c.intensity_ssd / n, 2e-3);
          EXPECT_NEAR(static_cast<double>(g.depth_pixels), static_cast<double>(c.depth_pixels),
                      0.01 * n);
          EXPECT_NEAR(static_cast<double>(g.depth_missing), static_cast<double>(c.depth_missing),
                      0.01 * n);
          const double slack = mode == RenderMode::warp ? 4.0 : 1.0;
          EXPECT_NEAR(g.depth_ssd / n, c.depth_ssd / n, slack * 1e-5);
          expect_robust_sums_agree(g, c, slack);
        }
        // The ranking the optimiser sees: the candidate at the observed pose first.
        for (std::size_t i = 1; i < candidates.size(); ++i) {
          EXPECT_LT(on_gpu[0].score(), on_gpu[i].score()) << i;
        }
      }
    }
  }
}

// What analysis by synthesis asks in turn: views of odd sizes with the principal point off
// centre (crops of a camera frame), a smaller capacity than the view default, one size after
// another, with depth and a mask.
TEST(GlesRenderer, ComparesCropsOfChangingSizesAsTheCpuDoes) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto& f = fixture();
  auto gles = GlesRenderer::create(*gl.context, f.file, {}, {256, 256, 16}).value();
  const auto cpu = CpuRenderer::create(f.file).value();
  const auto v = views();
  for (const Intrinsics& k : {Intrinsics{60.0f, 60.0f, 20.3f, 17.1f, 53, 41},
                              Intrinsics{120.0f, 120.0f, 40.6f, 34.2f, 106, 82},
                              Intrinsics{30.0f, 30.0f, 10.15f, 8.55f, 27, 21}}) {
    SCOPED_TRACE(testing::Message() << k.width << "x" << k.height);
    Image observed(k.pixels());
    ASSERT_TRUE(cpu.render(k, v[1], RenderMode::fast, observed.buffers()));
    std::vector<Pose> candidates(3, v[1]);
    candidates[1].translation.x += 0.01f;
    candidates[2].translation.y -= 0.02f;
    const lfr::lf::ObservedImage o{observed.rgb, observed.depth, observed.mask};
    std::vector<lfr::lf::Dissimilarity> on_cpu(candidates.size());
    std::vector<lfr::lf::Dissimilarity> on_gpu(candidates.size());
    Image scratch(k.pixels());
    ASSERT_TRUE(
        cpu.render_and_compare(k, candidates, RenderMode::fast, o, scratch.buffers(), on_cpu));
    ASSERT_TRUE(gles.render_and_compare(k, candidates, RenderMode::fast, o, on_gpu));
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      SCOPED_TRACE(testing::Message() << "candidate " << i);
      EXPECT_NEAR(on_gpu[i].robust_score(), on_cpu[i].robust_score(), 0.05);
      expect_robust_sums_agree(on_gpu[i], on_cpu[i]);
    }
  }
}

// One renderer per object, each on its own context, on one thread (what the recogniser does
// with several light fields): calls take turns, each in its renderer's context.
TEST(GlesRenderer, RenderersOnSeveralContextsOfOneThreadTakeTurns) {
  const auto& f = fixture();
  lfr::testing::GlFixture first;
  LFR_NEED_GL(first);
  auto a = GlesRenderer::create(*first.context, f.file).value();
  lfr::testing::GlFixture second;  // created last: its context is the current one
  LFR_NEED_GL(second);
  // Another object for the second (GL names repeat across contexts: with the same light
  // field a call in the wrong context would render the right picture by chance).
  static const lfr::testing::MeshLightField other(
      lfr::testing::sphere_mesh({0.1f, 0.0f, 0.0f}, 0.03f, 3), 2, 64);
  auto b = GlesRenderer::create(*second.context, other.file).value();
  const auto v = views();
  std::array<Image, 2> expected{Image(kView.pixels()), Image(kView.pixels())};
  ASSERT_TRUE(CpuRenderer::create(f.file).value().render(kView, v[1], RenderMode::fast,
                                                         expected[0].buffers()));
  ASSERT_TRUE(CpuRenderer::create(other.file)
                  .value()
                  .render(kView, v[1], RenderMode::fast, expected[1].buffers()));
  for (int round = 0; round < 2; ++round) {
    for (std::size_t i = 0; i < 2; ++i) {
      GlesRenderer* r = i == 0 ? &a : &b;
      const Image& want = expected[i];
      Image got(kView.pixels());
      ASSERT_TRUE(r->render(kView, v[1], RenderMode::fast, got.buffers()));
      EXPECT_GE(lfr::testing::view_parity(want, got).iou, 0.99) << "round " << round << " " << i;
      std::array<lfr::lf::Dissimilarity, 1> d{};
      const lfr::lf::ObservedImage o{want.rgb, want.depth, want.mask};
      ASSERT_TRUE(r->render_and_compare(kView, std::span(&v[1], 1), RenderMode::fast, o, d));
      EXPECT_LT(d[0].robust_score(), 0.1) << "round " << round;
    }
  }
}

TEST(GlesRenderer, ComparesWhatItRendersExactly) {
  // The GPU's own view compared with itself on the GPU: nothing differs.
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto& f = fixture();
  auto gles = GlesRenderer::create(*gl.context, f.file).value();
  const Pose pose = views()[1];
  Image own(kView.pixels());
  ASSERT_TRUE(gles.render(kView, pose, RenderMode::paper, own.buffers()));
  const lfr::lf::ObservedImage o{own.rgb, own.depth, own.mask};
  std::array<lfr::lf::Dissimilarity, 1> d{};
  ASSERT_TRUE(gles.render_and_compare(kView, std::span(&pose, 1), RenderMode::paper, o, d));
  const auto expected = lfr::lf::compare_view(kView, own.buffers(), o).value();
  EXPECT_EQ(d[0].pixels, expected.pixels);
  EXPECT_EQ(d[0].depth_pixels, expected.depth_pixels);
  EXPECT_EQ(d[0].depth_missing, 0u);
  EXPECT_EQ(d[0].intensity_ssd, 0.0);
  EXPECT_EQ(d[0].depth_ssd, 0.0);
}

// Relative agreement of two sums, with a floor for sums near zero.
void expect_relative(double gpu, double cpu, double rel, const char* what) {
  EXPECT_NEAR(gpu, cpu, rel * std::max(std::abs(cpu), 1e-6)) << what;
}

TEST(GlesRenderer, ComputesTheRobustSumsAsCompareViewDoesOnTheSameViews) {
  // Each candidate's own GPU view compared on the CPU: the same images, so the counts are
  // equal and the float sums agree to float rounding. The observed image is unlike any
  // candidate's: one of the views, its light changed, its left part behind an occluder of
  // another colour 5 cm nearer, which its mask leaves out.
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto& f = fixture();
  auto gles = GlesRenderer::create(*gl.context, f.file).value();
  const auto cpu = CpuRenderer::create(f.file).value();
  const auto v = views();
  Image observed(kView.pixels());
  ASSERT_TRUE(cpu.render(kView, v[0], RenderMode::fast, observed.buffers()));
  for (std::uint8_t& c : observed.rgb) {
    c = static_cast<std::uint8_t>(std::min(255L, std::lround(0.8 * c + 12.0)));
  }
  for (std::size_t i = 0; i < kView.pixels(); ++i) {
    if (i % kView.width < 40 && observed.mask[i] != 0) {
      observed.rgb[3 * i] = 220;
      observed.depth[i] -= 0.05f;
      observed.mask[i] = 0;
    }
  }
  std::vector<Pose> candidates{v[0], v[1], v[2]};
  for (int i = 1; i < 4; ++i) {
    Pose p = v[0];
    p.translation += glm::vec3(0.006f * static_cast<float>(i), -0.004f, 0.01f);
    candidates.push_back(p);
  }
  for (const bool with_depth : {false, true}) {
    for (const bool with_mask : {false, true}) {
      lfr::lf::ObservedImage o{observed.rgb, {}, {}};
      if (with_depth) {
        o.depth = observed.depth;
        o.depth_truncation_m = 0.03f;  // the uniform reaches the shader
      }
      if (with_mask) {
        o.mask = observed.mask;
      }
      std::vector<lfr::lf::Dissimilarity> on_gpu(candidates.size());
      ASSERT_TRUE(gles.render_and_compare(kView, candidates, RenderMode::fast, o, on_gpu));
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        SCOPED_TRACE(testing::Message()
                     << "candidate " << i << " depth " << with_depth << " mask " << with_mask);
        Image own(kView.pixels());
        ASSERT_TRUE(gles.render(kView, candidates[i], RenderMode::fast, own.buffers()));
        const auto c = lfr::lf::compare_view(kView, own.buffers(), o).value();
        const auto& g = on_gpu[i];
        EXPECT_GT(c.covered, 300u);
        EXPECT_EQ(g.covered, c.covered);
        EXPECT_EQ(g.correlated, c.correlated);
        EXPECT_EQ(g.only_rendered, c.only_rendered);
        EXPECT_EQ(g.only_observed, c.only_observed);
        EXPECT_EQ(g.depth_pixels, c.depth_pixels);
        EXPECT_EQ(g.depth_missing, c.depth_missing);
        EXPECT_EQ(with_mask, c.only_rendered > 0);
        EXPECT_EQ(with_depth, c.depth_robust > 0.0);
        expect_relative(g.sum_r, c.sum_r, 1e-4, "sum_r");
        expect_relative(g.sum_o, c.sum_o, 1e-4, "sum_o");
        expect_relative(g.sum_rr, c.sum_rr, 1e-4, "sum_rr");
        expect_relative(g.sum_oo, c.sum_oo, 1e-4, "sum_oo");
        expect_relative(g.sum_ro, c.sum_ro, 1e-4, "sum_ro");
        expect_relative(g.depth_robust, c.depth_robust, 1e-3, "depth_robust");
        const double tau = o.depth_truncation_m;
        EXPECT_NEAR(g.robust_score({}, tau), c.robust_score({}, tau), 1e-3);
      }
    }
  }
}

TEST(GlesRenderer, RefusesWhatIsBeyondItsCapacity) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto& f = fixture();
  lfr::lf::GlesRendererOptions options;
  options.max_width = 64;
  options.max_height = 64;
  options.max_batch = 2;
  auto gles = GlesRenderer::create(*gl.context, f.file, {}, options).value();
  const Pose pose = views()[0];
  Image big(kView.pixels());
  auto r = gles.render(kView, pose, RenderMode::fast, big.buffers());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), Error::invalid_argument);
  const Intrinsics small{60.0f, 60.0f, 32.0f, 32.0f, 64, 64};
  Image wrong(10);
  EXPECT_EQ(gles.render(small, pose, RenderMode::fast, wrong.buffers()).error(),
            Error::invalid_argument);
  Image ok(small.pixels());
  EXPECT_TRUE(gles.render(small, pose, RenderMode::fast, ok.buffers()));
  const std::array<Pose, 3> three{pose, pose, pose};
  std::array<lfr::lf::Dissimilarity, 3> d{};
  const lfr::lf::ObservedImage o{ok.rgb, {}, {}};
  EXPECT_EQ(gles.render_and_compare(small, three, RenderMode::fast, o, d).error(),
            Error::invalid_argument);
  EXPECT_TRUE(gles.render_and_compare(small, std::span(three).first(2), RenderMode::fast, o,
                                      std::span(d).first(2)));
  // The forward warp within the same capacity: two candidates, not three.
  EXPECT_TRUE(gles.render(small, pose, RenderMode::warp, ok.buffers()));
  EXPECT_EQ(gles.render_and_compare(small, three, RenderMode::warp, o, d).error(),
            Error::invalid_argument);
  EXPECT_TRUE(gles.render_and_compare(small, std::span(three).first(2), RenderMode::warp, o,
                                      std::span(d).first(2)));
  EXPECT_EQ(gles.render(small, pose, static_cast<RenderMode>(4), ok.buffers()).error(),
            Error::invalid_argument);
  lfr::lf::ObservedImage no_tau{ok.rgb, ok.depth, {}};
  no_tau.depth_truncation_m = 0.0f;
  EXPECT_EQ(gles.render_and_compare(small, std::span(three).first(2), RenderMode::fast, no_tau,
                                    std::span(d).first(2))
                .error(),
            Error::invalid_argument);
  lfr::lf::GlesRendererOptions none;
  none.max_batch = 0;
  EXPECT_EQ(GlesRenderer::create(*gl.context, f.file, {}, none).error().error,
            Error::invalid_argument);
}

TEST(GlesRenderer, BuildsOnlyTheModesAskedForAndRendersThemAsAll) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto& f = fixture();
  auto all = GlesRenderer::create(*gl.context, f.file).value();
  lfr::lf::GlesRendererOptions options;
  options.modes = lfr::lf::mode_bit(RenderMode::fast) | lfr::lf::mode_bit(RenderMode::warp);
  auto two = GlesRenderer::create(*gl.context, f.file, {}, options).value();
  const Pose pose = views()[1];
  for (const RenderMode m : {RenderMode::fast, RenderMode::warp}) {
    Image a(kView.pixels());
    Image b(kView.pixels());
    ASSERT_TRUE(all.render(kView, pose, m, a.buffers()));
    ASSERT_TRUE(two.render(kView, pose, m, b.buffers()));
    EXPECT_EQ(a.rgb, b.rgb) << lfr::lf::name(m);
    EXPECT_EQ(a.depth, b.depth) << lfr::lf::name(m);
  }
  // The modes left out are refused, as a mode the renderer does not have.
  Image v(kView.pixels());
  const std::array<Pose, 1> one{pose};
  std::array<lfr::lf::Dissimilarity, 1> d{};
  const lfr::lf::ObservedImage o{v.rgb, {}, {}};
  for (const RenderMode m : {RenderMode::naive, RenderMode::paper}) {
    EXPECT_EQ(two.render(kView, pose, m, v.buffers()).error(), Error::unsupported_mode);
    EXPECT_EQ(two.submit(kView, pose, m).error(), Error::unsupported_mode);
    EXPECT_EQ(two.render_and_compare(kView, one, m, o, d).error(), Error::unsupported_mode);
  }
  EXPECT_TRUE(two.render_and_compare(kView, one, RenderMode::fast, o, d));
  // No mode, or a bit that is none, is no renderer.
  for (const std::uint32_t modes : {0u, lfr::lf::kAllModeBits + 1}) {
    lfr::lf::GlesRendererOptions bad;
    bad.modes = modes;
    EXPECT_EQ(GlesRenderer::create(*gl.context, f.file, {}, bad).error().error,
              Error::invalid_argument);
  }
}

TEST(GlesRenderer, PipelinedViewsComeBackInOrderAsRendered) {
  // Two views in flight: each collected image is the one render() gives for its pose.
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto& f = fixture();
  auto gles = GlesRenderer::create(*gl.context, f.file).value();
  const auto v = views();
  std::vector<Image> direct;
  for (const Pose& pose : v) {
    direct.emplace_back(kView.pixels());
    ASSERT_TRUE(gles.render(kView, pose, RenderMode::fast, direct.back().buffers()));
  }
  ASSERT_TRUE(gles.submit(kView, v[0], RenderMode::fast));
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i + 1 < v.size()) {
      ASSERT_TRUE(gles.submit(kView, v[i + 1], RenderMode::fast));
      // A third in flight, or a single render() meanwhile, is refused.
      if (i == 0) {
        EXPECT_EQ(gles.submit(kView, v[0], RenderMode::fast).error(), Error::invalid_argument);
        Image other(kView.pixels());
        EXPECT_EQ(gles.render(kView, v[0], RenderMode::fast, other.buffers()).error(),
                  Error::invalid_argument);
      }
    }
    Image got(kView.pixels());
    ASSERT_TRUE(gles.collect(got.buffers()));
    EXPECT_EQ(got.rgb, direct[i].rgb) << i;
    EXPECT_EQ(got.mask, direct[i].mask) << i;
    EXPECT_EQ(got.depth, direct[i].depth) << i;
  }
  Image none(kView.pixels());
  EXPECT_EQ(gles.collect(none.buffers()).error(), Error::invalid_argument);
}

TEST(GlesRenderer, RefusesCallsFromAnotherThread) {
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  const auto& f = fixture();
  auto gles = GlesRenderer::create(*gl.context, f.file).value();
  Image view(kView.pixels());
  std::optional<Error> from_other;
  std::thread t([&] {
    auto r = gles.render(kView, views()[0], RenderMode::fast, view.buffers());
    if (!r) {
      from_other = r.error();
    }
  });
  t.join();
  ASSERT_TRUE(from_other.has_value());
  EXPECT_EQ(*from_other, Error::wrong_thread);
  EXPECT_TRUE(gles.render(kView, views()[0], RenderMode::fast, view.buffers()));
}

}  // namespace
