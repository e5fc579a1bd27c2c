// GLES and CPU renderers agree on every sample model (../shared/data/models, the meshes of
// the acquire tests): for each, a light field is acquired and random views are rendered by
// both in every mode; the bounds hold per view (mean absolute colour difference
// <= 2/255 over the pixels both cover, coverage IoU >= 0.99, depth within 1 % of the object
// radius for 99 % of those pixels). On llvmpipe in CI; missing data fails there.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>

#include "../lf/mesh_support.hpp"
#include "../lf/view_parity.hpp"
#include "cli_values.hpp"
#include "lfr/lf/gles/gles_renderer.hpp"
#include "lfr/lf/offline/acquisition.hpp"
#include "lfr/lf/offline/codec_encoder.hpp"
#include "lfr/lf/render/cpu_renderer.hpp"
#include "lfr/testing/data_required.hpp"
#include "lfr/testing/gl_fixture.hpp"
#include "mesh_loader.hpp"

namespace {

using lfr::lf::RenderMode;

class GlesModelParity : public ::testing::TestWithParam<const char*> {};

TEST_P(GlesModelParity, EveryModeMatchesTheCpu) {
  const std::string path = std::string(LFR_DATA_DIR) + "/models/" + GetParam();
  LFR_NEED_DATA(path);
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  auto& context = gl.context;
  const auto mesh = lfr::tools::load_mesh(path, 1.0f);
  ASSERT_TRUE(mesh) << mesh.error();
  const auto acquired = lfr::testing::acquire_file(*mesh, 2, 64);
  const auto& file = acquired->file();
  const auto& info = file.info();
  const auto cpu = lfr::lf::CpuRenderer::create(file).value();
  auto gles = lfr::lf::GlesRenderer::create(*context, file, {}, {96, 80, 1});
  ASSERT_TRUE(gles) << lfr::lf::message(gles.error().error) << ": " << gles.error().log;
  lfr::tools::RandomViews views(7);
  for (int v = 0; v < 3; ++v) {
    const lfr::lf::Pose pose = views.next(info, 2.0f);
    const lfr::lf::Intrinsics k = lfr::tools::framing_intrinsics(info, pose, 96, 80);
    for (const RenderMode mode : {RenderMode::naive, RenderMode::paper, RenderMode::fast}) {
      SCOPED_TRACE(testing::Message() << "view " << v << ", " << lfr::lf::name(mode));
      lfr::testing::Image a(k.pixels());
      lfr::testing::Image b(k.pixels());
      ASSERT_TRUE(cpu.render(k, pose, mode, a.buffers()));
      ASSERT_TRUE(gles->render(k, pose, mode, b.buffers()));
      const auto p = lfr::testing::view_parity(a, b);
      EXPECT_GT(p.covered, 500u);
      EXPECT_LE(p.mean_abs_colour, 2.0 / 255.0);
      EXPECT_GE(p.iou, 0.99);
      EXPECT_LE(p.depth_error_p99, 0.01 * info.object_radius);
    }
  }
}

// The block codecs: the GPU samples the S3TC colour blocks as stored (where the driver has
// S3TC, as llvmpipe does), the CPU decodes them; both within the bounds.
class GlesCodecParity : public ::testing::TestWithParam<lfr::lf::Codec> {};

TEST_P(GlesCodecParity, BlockCodecsRenderAsTheCpuDecodesThem) {
  const std::string path = std::string(LFR_DATA_DIR) + "/models/duck/duck.obj";
  LFR_NEED_DATA(path);
  lfr::testing::GlFixture gl;
  LFR_NEED_GL(gl);
  auto& context = gl.context;
  const auto mesh = lfr::tools::load_mesh(path, 1.0f);
  ASSERT_TRUE(mesh) << mesh.error();
  const auto acquired = lfr::testing::acquire_file(*mesh, 2, 64, GetParam());
  const auto& file = acquired->file();
  const auto& info = file.info();
  const auto cpu = lfr::lf::CpuRenderer::create(file).value();
  auto gles = lfr::lf::GlesRenderer::create(*context, file, {}, {96, 80, 1});
  ASSERT_TRUE(gles) << lfr::lf::message(gles.error().error) << ": " << gles.error().log;
  const auto& ext = context->info().extensions;
  EXPECT_EQ(gles->samples_codec_natively(),
            GetParam() == lfr::lf::Codec::dxt3       ? ext.texture_compression_s3tc
            : GetParam() == lfr::lf::Codec::etc2_eac ? true  // OpenGL ES 3.0 requires ETC2
                                                     : ext.texture_compression_dxt1);
  // Rendered from a preparation of the depth alone where the colour blocks are sampled, and
  // of nothing decoded where the depth blocks go up too (bc1_bc4's and etc2_eac's).
  const bool depth_blocks =
      GetParam() == lfr::lf::Codec::bc1_bc4 || GetParam() == lfr::lf::Codec::etc2_eac;
  lfr::lf::GlesRendererOptions codes;
  codes.depth_blocks = false;
  EXPECT_EQ(lfr::lf::GlesRenderer::maps_needed(*context, GetParam()),
            !gles->samples_codec_natively() ? lfr::lf::PreparedMaps::colour_and_depth
            : depth_blocks                  ? lfr::lf::PreparedMaps::blocks
                                            : lfr::lf::PreparedMaps::depth_only);
  EXPECT_EQ(lfr::lf::GlesRenderer::maps_needed(*context, GetParam(), codes),
            gles->samples_codec_natively() ? lfr::lf::PreparedMaps::depth_only
                                           : lfr::lf::PreparedMaps::colour_and_depth);
  EXPECT_EQ(gles->samples_depth_natively(), depth_blocks && gles->samples_codec_natively());
  lfr::tools::RandomViews views(3);
  for (int v = 0; v < 3; ++v) {
    const lfr::lf::Pose pose = views.next(info, 2.0f);
    const lfr::lf::Intrinsics k = lfr::tools::framing_intrinsics(info, pose, 96, 80);
    SCOPED_TRACE(testing::Message() << "view " << v);
    lfr::testing::Image a(k.pixels());
    lfr::testing::Image b(k.pixels());
    ASSERT_TRUE(cpu.render(k, pose, RenderMode::fast, a.buffers()));
    ASSERT_TRUE(gles->render(k, pose, RenderMode::fast, b.buffers()));
    const auto p = lfr::testing::view_parity(a, b);
    EXPECT_GT(p.covered, 500u);
    EXPECT_LE(p.mean_abs_colour, 2.0 / 255.0);
    EXPECT_GE(p.iou, 0.99);
    EXPECT_LE(p.depth_error_p99, 0.01 * info.object_radius);
  }
}

INSTANTIATE_TEST_SUITE_P(Codecs, GlesCodecParity,
                         ::testing::Values(lfr::lf::Codec::bc1_bc4, lfr::lf::Codec::dxt3,
                                           lfr::lf::Codec::etc2_eac),
                         [](const auto& param) { return std::string(lfr::lf::name(param.param)); });

INSTANTIATE_TEST_SUITE_P(SampleModels, GlesModelParity,
                         ::testing::Values("banana/banana.obj", "cup/textured-0008192.obj",
                                           "duck/duck.obj", "pan/pan_tefal.obj",
                                           "spot/spot_triangulated.obj",
                                           "ycb_banana/textured_simple_reoriented.obj",
                                           "ycb_scissors/textured_simple_reoriented.obj"),
                         [](const auto& param) {
                           std::string name = param.param;
                           return name.substr(0, name.find('/'));
                         });

}  // namespace
