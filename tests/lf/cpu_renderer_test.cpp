#include "lfr/lf/render/cpu_renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "lfr/lf/offline/acquisition.hpp"
#include "lfr/lf/offline/codec_encoder.hpp"
#include "lfr/lf/offline/mesh_renderer.hpp"
#include "lfr/lf/render/prepared_light_field.hpp"
#include "mesh_support.hpp"
#include "view_parity.hpp"

namespace {

using lfr::lf::CpuRenderer;
using lfr::lf::RenderMode;

// A striped sphere: stripes show ghosting the way texture does, and the answer is known.
lfr::lf::Mesh striped_sphere() {
  auto mesh = lfr::testing::sphere_mesh({0.02f, 0.0f, -0.01f}, 0.1f, 5);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3 p = (mesh.positions[i] - glm::vec3(0.02f, 0.0f, -0.01f)) / 0.1f;
    const float s = 0.5f + 0.5f * std::sin(12.0f * p.x + 4.0f * p.y);
    mesh.colours[i] = glm::vec3(s, 0.3f + 0.4f * p.z * p.z, 1.0f - s);
  }
  return mesh;
}

const lfr::testing::MeshLightField& fixture() {
  // 162 cameras: enough for the checks, cheap under sanitizers and qemu.
  static const lfr::testing::MeshLightField f(striped_sphere(), 2, 64);
  return f;
}

using lfr::testing::Image;

struct Scores {
  double psnr_union;     // dB over pixels either image covers
  double psnr_interior;  // dB over pixels both cover
  double iou;
  double mean_depth_error;  // metres, where both cover
};

Scores compare(const Image& truth, const Image& view) {
  double se = 0;
  double se_in = 0;
  std::size_t n = 0;
  std::size_t both = 0;
  double depth_error = 0;
  for (std::size_t i = 0; i < truth.mask.size(); ++i) {
    const bool a = truth.mask[i] != 0;
    const bool b = view.mask[i] != 0;
    if (!a && !b) {
      continue;
    }
    ++n;
    for (std::size_t c = 0; c < 3; ++c) {
      const double d = double(truth.rgb[i * 3 + c]) - double(view.rgb[i * 3 + c]);
      se += d * d;
      se_in += a && b ? d * d : 0.0;
    }
    if (a && b) {
      ++both;
      depth_error += double(std::abs(truth.depth[i] - view.depth[i]));
    }
  }
  auto db = [](double s, std::size_t k) {
    return 10.0 * std::log10(255.0 * 255.0 * double(k) / std::max(s, 1e-9));
  };
  return {db(se, n * 3), db(se_in, both * 3), double(both) / double(n),
          depth_error / double(std::max<std::size_t>(both, 1))};
}

lfr::lf::Pose view_from(const glm::vec3& dir, float distance) {
  const glm::vec3 c = fixture().file.info().centre;
  return lfr::lf::Pose::look_at(c + distance * glm::normalize(dir), c, {0, 1, 0});
}

lfr::lf::Intrinsics intrinsics(std::uint32_t size) {
  return {90.0f * float(size) / 64.0f,
          90.0f * float(size) / 64.0f,
          float(size) / 2.0f,
          float(size) / 2.0f,
          size,
          size};
}

class RendererView : public ::testing::TestWithParam<int> {};

TEST_P(RendererView, PaperAndFastMatchTheMeshAndNaiveGhosts) {
  const auto& f = fixture();
  const auto renderer = CpuRenderer::create(f.file).value();
  const lfr::lf::MeshRenderer truth_renderer(f.mesh);
  const glm::vec3 dirs[] = {{0, 0, -1}, {1, 0.3f, 0.2f}, {-0.4f, -1, 0.5f}, {0.2f, 0.7f, 1}};
  const auto pose = view_from(dirs[GetParam()], 0.4f);
  const auto k = intrinsics(64);
  Image truth(k.pixels());
  ASSERT_TRUE(truth_renderer.render(k, pose, truth.buffers()));
  Scores scores[4];
  for (RenderMode m : lfr::all_values<RenderMode>()) {
    Image view(k.pixels());
    ASSERT_TRUE(renderer.render(k, pose, m, view.buffers()));
    scores[static_cast<int>(m)] = compare(truth, view);
  }
  const auto& naive = scores[0];
  const auto& paper = scores[1];
  const auto& fast = scores[2];
  const auto& warp = scores[3];
  for (const Scores* s : {&paper, &fast, &warp}) {
    EXPECT_GT(s->psnr_interior, 32.0);
    // Small 64x64 maps: silhouettes are a texel coarse, hence the modest union figure.
    EXPECT_GT(s->psnr_union, 24.0);
    EXPECT_GT(s->iou, 0.97);
    EXPECT_LT(s->mean_depth_error, 0.01 * 0.1) << "within 1 % of the radius on average";
  }
  EXPECT_LT(naive.psnr_interior, paper.psnr_interior - 3.0) << "no depth correction, ghosting";
  EXPECT_EQ(fast.psnr_union, paper.psnr_union) << "fast finds paper's surface";
  // Cracks between splats or an occluder's spilled edge would cost the warp whole pixels.
  EXPECT_GT(warp.psnr_union, paper.psnr_union - 0.5) << "warp is at least as good as paper";
}

INSTANTIATE_TEST_SUITE_P(Viewpoints, RendererView, ::testing::Range(0, 4));

// Direction v of n spread over the sphere (a golden-angle spiral).
glm::vec3 spiral_direction(int v, int n) {
  const float a = 2.39996f * float(v);
  const float z = 1.0f - 2.0f * (float(v) + 0.5f) / float(n);
  return {std::cos(a) * std::sqrt(1 - z * z), std::sin(a) * std::sqrt(1 - z * z), z};
}

// Three balls that hide one another from many viewpoints: depth discontinuities, occlusion
// and rays that pass between the parts.
lfr::lf::Mesh three_balls_mesh() {
  auto mesh = lfr::testing::sphere_mesh({0.0f, 0.0f, 0.0f}, 0.06f, 3);
  lfr::testing::append_mesh(mesh, lfr::testing::sphere_mesh({0.07f, 0.02f, 0.03f}, 0.035f, 3));
  lfr::testing::append_mesh(mesh, lfr::testing::sphere_mesh({-0.05f, 0.06f, -0.04f}, 0.03f, 3));
  return mesh;
}

std::unique_ptr<lfr::testing::AcquiredLightField> three_balls() {
  return lfr::testing::acquire_file(three_balls_mesh(), 2, 64);
}

// `fast` is `paper` with the work it can prove useless skipped: the same first depth
// agreement, hence the same image, byte for byte, from any viewpoint.
TEST(CpuRenderer, FastRendersExactlyWhatPaperRenders) {
  const auto balls = three_balls();
  const lfr::lf::LightFieldFile* files[] = {&fixture().file, &balls->file()};
  const auto k = intrinsics(64);
  int compared = 0;
  for (const auto* file : files) {
    const auto renderer = CpuRenderer::create(*file).value();
    const glm::vec3 c = file->info().centre;
    const float r = file->info().object_radius;
    for (int v = 0; v < 12; ++v) {
      // Directions spread over the sphere, distances from just outside the camera sphere to
      // far away, one view from inside the bounding sphere's reach.
      const glm::vec3 dir = spiral_direction(v, 12);
      const float distance = r * (v == 0 ? 1.3f : 2.0f + 0.5f * float(v % 5));
      const auto pose = lfr::lf::Pose::look_at(c + distance * dir, c, {0.3f, 1, 0.1f});
      Image paper(k.pixels());
      Image fast(k.pixels());
      ASSERT_TRUE(renderer.render(k, pose, RenderMode::paper, paper.buffers()));
      ASSERT_TRUE(renderer.render(k, pose, RenderMode::fast, fast.buffers()));
      EXPECT_EQ(paper.rgb, fast.rgb) << "view " << v;
      EXPECT_EQ(paper.mask, fast.mask) << "view " << v;
      EXPECT_EQ(paper.depth, fast.depth) << "view " << v;
      compared += std::count(paper.mask.begin(), paper.mask.end(), 255);
    }
  }
  EXPECT_GT(compared, 12 * 64 * 64 / 10) << "the views must show the objects";
}

// The warp finds paper's surfaces by warping instead of searching: where three balls hide
// one another (occlusion edges, rays between the parts, a view from inside the bounding
// sphere's reach), it covers what paper covers and shows the same colours and depths.
TEST(CpuRenderer, WarpShowsWhatPaperShowsAcrossOcclusions) {
  const auto mesh = three_balls_mesh();
  const auto balls = lfr::testing::acquire_file(mesh, 2, 64);
  const auto renderer = CpuRenderer::create(balls->file()).value();
  const lfr::lf::MeshRenderer truth_renderer(mesh);
  const glm::vec3 c = balls->file().info().centre;
  const float r = balls->file().info().object_radius;
  const auto k = intrinsics(64);
  std::size_t both = 0;
  std::size_t either = 0;
  double colour_error = 0.0;
  double paper_depth_error = 0.0;  // against the mesh, where all three cover
  double warp_depth_error = 0.0;
  std::size_t all_three = 0;
  for (int v = 0; v < 12; ++v) {
    const glm::vec3 dir = spiral_direction(v, 12);
    const float distance = r * (v == 0 ? 1.3f : 2.0f + 0.5f * float(v % 5));
    const auto pose = lfr::lf::Pose::look_at(c + distance * dir, c, {0.3f, 1, 0.1f});
    Image truth(k.pixels());
    Image paper(k.pixels());
    Image warp(k.pixels());
    ASSERT_TRUE(truth_renderer.render(k, pose, truth.buffers()));
    ASSERT_TRUE(renderer.render(k, pose, RenderMode::paper, paper.buffers()));
    ASSERT_TRUE(renderer.render(k, pose, RenderMode::warp, warp.buffers()));
    for (std::size_t i = 0; i < k.pixels(); ++i) {
      const bool p = paper.mask[i] != 0;
      const bool w = warp.mask[i] != 0;
      either += p || w ? 1 : 0;
      if (p && w) {
        ++both;
        for (std::size_t ch = 0; ch < 3; ++ch) {
          colour_error += std::abs(double(paper.rgb[i * 3 + ch]) - double(warp.rgb[i * 3 + ch]));
        }
        if (truth.mask[i] != 0) {
          ++all_three;
          paper_depth_error += std::abs(double(paper.depth[i]) - double(truth.depth[i]));
          warp_depth_error += std::abs(double(warp.depth[i]) - double(truth.depth[i]));
        }
      } else if (!w) {
        EXPECT_EQ(warp.depth[i], 0.0f);
        EXPECT_EQ(warp.rgb[i * 3], 0);
      }
    }
  }
  ASSERT_GT(both, 12u * 64u * 64u / 10u) << "the views must show the balls";
  EXPECT_GT(double(both) / double(either), 0.99) << "coverage IoU";
  EXPECT_LT(colour_error / double(3 * both), 2.0) << "mean colour difference, of 255";
  // paper's depth is its first sample that agrees within the tolerance, so up to a tolerance
  // in front of the surface; the warp's is moved onto a camera's surface.
  EXPECT_LT(warp_depth_error / double(all_three), double(r) / 128.0) << "metres, mean";
  EXPECT_LT(warp_depth_error, paper_depth_error);
}

// The warp shades a pixel whose cameras agree on a surface they see from inside it from their
// warped samples alone: it shows what confirming every pixel by probes shows. Three balls
// (occlusion edges, where a camera sees another surface or none) and the striped sphere
// (texture, where a misplaced sample shows), small and large: a coarse level's splats are the
// widest, and reach furthest past the view's silhouette.
TEST(CpuRenderer, WarpShadesInteriorPixelsAsTheProbesDo) {
  const auto balls = lfr::testing::acquire_file(three_balls_mesh(), 2, 64);
  lfr::lf::RenderSettings probed_settings;
  probed_settings.warp_interior = false;
  for (const lfr::lf::LightFieldFile* file : {&balls->file(), &fixture().file}) {
    const auto shortcut = CpuRenderer::create(*file).value();
    const auto probed = CpuRenderer::create(*file, probed_settings).value();
    const glm::vec3 c = file->info().centre;
    const float r = file->info().object_radius;
    for (const std::uint32_t size : {32u, 64u, 128u}) {
      const auto k = intrinsics(size);
      std::size_t only_shortcut = 0;
      std::size_t covered = 0;
      std::size_t differ = 0;
      double colour = 0.0;
      double depth = 0.0;
      std::size_t either = 0;
      for (int v = 0; v < 8; ++v) {
        const glm::vec3 dir = spiral_direction(v, 8);
        const auto pose =
            lfr::lf::Pose::look_at(c + r * (2.5f + 0.5f * float(v % 3)) * dir, c, {0.3f, 1, 0.1f});
        Image a_view(k.pixels());
        Image b_view(k.pixels());
        ASSERT_TRUE(shortcut.render(k, pose, RenderMode::warp, a_view.buffers()));
        ASSERT_TRUE(probed.render(k, pose, RenderMode::warp, b_view.buffers()));
        for (std::size_t i = 0; i < k.pixels(); ++i) {
          const bool sa = a_view.mask[i] != 0;
          const bool sb = b_view.mask[i] != 0;
          either += sa || sb ? 1 : 0;
          only_shortcut += sa && !sb ? 1 : 0;
          if (!(sa && sb)) {
            continue;
          }
          ++covered;
          bool same = a_view.depth[i] == b_view.depth[i];
          for (std::size_t ch = 0; ch < 3; ++ch) {
            colour += std::abs(double(a_view.rgb[i * 3 + ch]) - double(b_view.rgb[i * 3 + ch]));
            same = same && a_view.rgb[i * 3 + ch] == b_view.rgb[i * 3 + ch];
          }
          depth += std::abs(double(a_view.depth[i]) - double(b_view.depth[i]));
          differ += same ? 0 : 1;
        }
      }
      SCOPED_TRACE(size);
      ASSERT_GT(covered, 8u * size * size / 10u) << "the views must show the object";
      EXPECT_GT(differ, covered / 4) << "the shortcut is taken";
      EXPECT_GE(double(covered) / double(either), 0.995) << "coverage IoU";
      EXPECT_LE(only_shortcut, either / 1000) << "spilled past a silhouette or an occluder's edge";
      EXPECT_LT(colour / double(3 * covered), 1.0) << "mean colour difference, of 255";
      EXPECT_LT(depth / double(covered), 0.002 * double(r)) << "metres, mean";
    }
  }
}

// A view from inside the bounding sphere, near the surface, sees texels wider than the
// largest splat: where nothing was warped the warp searches, and shows what paper shows.
TEST(CpuRenderer, WarpShowsWhatPaperShowsFromInsideTheBoundingSphere) {
  auto mesh = lfr::testing::sphere_mesh({0.0f, 0.0f, 0.0f}, 0.08f, 4);
  lfr::testing::append_mesh(mesh, lfr::testing::sphere_mesh({0.05f, -0.03f, 0.07f}, 0.04f, 3));
  const auto spheres = lfr::testing::acquire_file(mesh, 2, 64);
  const auto renderer = CpuRenderer::create(spheres->file()).value();
  const glm::vec3 c = spheres->file().info().centre;
  const float r = spheres->file().info().object_radius;
  const lfr::lf::Intrinsics k{110.0f, 110.0f, 48.0f, 40.0f, 96, 80};
  for (const glm::vec3& dir : {glm::vec3(-1.0f, 0.0f, 0.0f), glm::vec3(0.0f, -0.6f, 0.8f)}) {
    const auto pose = lfr::lf::Pose::look_at(c + 0.9f * r * dir, c, {0.3f, 1, 0.1f});
    Image paper(k.pixels());
    Image warp(k.pixels());
    ASSERT_TRUE(renderer.render(k, pose, RenderMode::paper, paper.buffers()));
    ASSERT_TRUE(renderer.render(k, pose, RenderMode::warp, warp.buffers()));
    const auto p = lfr::testing::view_parity(paper, warp);
    EXPECT_GT(p.covered, k.pixels() / 2) << "the view is filled by the near sphere";
    EXPECT_GE(p.iou, 0.99);
    EXPECT_LE(p.mean_abs_colour, 2.0 / 255.0);
  }
}

// The warp makes the depth maps it warps into a cache of a few cameras' maps, each over a
// rectangle of its map, kept from view to view: a renderer that has rendered other views
// renders each view as a fresh one does, to the bit, whether its maps are read in place (raw)
// or decoded from blocks; from afar (coarse levels), nearer (the same cameras over larger
// rectangles), and from so near that a view uses more cameras than the cache holds.
TEST(CpuRenderer, WarpRendersTheSameWhateverItsCacheHolds) {
  for (const lfr::lf::Codec codec : {lfr::lf::Codec::raw, lfr::lf::Codec::bc1_bc4}) {
    if (!lfr::lf::can_encode(codec)) {
      continue;  // a build without the encoder (the aarch64 cross build): raw alone
    }
    const auto lf = lfr::testing::acquire_file(striped_sphere(), 2, 64, codec);
    const auto warm = CpuRenderer::create(lf->file()).value();
    const glm::vec3 c = lf->file().info().centre;
    const float r = lf->file().info().object_radius;
    const auto k = intrinsics(96);
    const glm::vec3 eye = c + 3.0f * r * glm::vec3(0.05f, 0, -1);
    const std::vector<lfr::lf::Pose> poses{
        lfr::lf::Pose::look_at(c + 8.0f * r * glm::vec3(0, 0, -1), c, {0, 1, 0}),
        // The object half out of the view, then in it from the same place: the same cameras,
        // over larger rectangles of their maps.
        lfr::lf::Pose::look_at(eye, c + glm::vec3(1.1f * r, 0.0f, 0.0f), {0, 1, 0}),
        lfr::lf::Pose::look_at(eye, c, {0, 1, 0}),
        lfr::lf::Pose::look_at(c + 3.0f * r * glm::vec3(0.2f, 0.1f, -1), c, {0, 1, 0}),
        lfr::lf::Pose::look_at(c + 1.3f * r * glm::vec3(0.1f, 0.8f, -1), c, {0, 1, 0}),
        lfr::lf::Pose::look_at(c + 8.0f * r * glm::vec3(0, 0, -1), c, {0, 1, 0}),
        lfr::lf::Pose::look_at(eye, c, {0, 1, 0})};
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const auto cold = CpuRenderer::create(lf->file()).value();
      Image a(k.pixels());
      Image b(k.pixels());
      ASSERT_TRUE(warm.render(k, poses[i], RenderMode::warp, a.buffers()));
      ASSERT_TRUE(cold.render(k, poses[i], RenderMode::warp, b.buffers()));
      EXPECT_GT(std::count(a.mask.begin(), a.mask.end(), 255), 300) << "view " << i;
      EXPECT_EQ(a.rgb, b.rgb) << lfr::lf::name(codec) << " view " << i;
      EXPECT_EQ(a.depth, b.depth) << lfr::lf::name(codec) << " view " << i;
      EXPECT_EQ(a.mask, b.mask) << lfr::lf::name(codec) << " view " << i;
    }
  }
}

// A view larger than the warp's band is rendered band after band: no seams, nothing lost.
TEST(CpuRenderer, WarpRendersAViewLargerThanItsBandWithoutSeams) {
  const auto renderer = CpuRenderer::create(fixture().file).value();
  const auto k = intrinsics(320);  // 102,400 pixels: four bands
  const auto pose = view_from({0.2f, -0.4f, -1.0f}, 0.3f);
  Image fast(k.pixels());
  Image warp(k.pixels());
  ASSERT_TRUE(renderer.render(k, pose, RenderMode::fast, fast.buffers()));
  ASSERT_TRUE(renderer.render(k, pose, RenderMode::warp, warp.buffers()));
  std::size_t both = 0;
  std::size_t either = 0;
  std::size_t holes = 0;  // inside fast's coverage (all four neighbours covered too)
  const auto w = static_cast<std::size_t>(k.width);
  for (std::size_t i = 0; i < k.pixels(); ++i) {
    const bool f = fast.mask[i] != 0;
    const bool v = warp.mask[i] != 0;
    either += f || v ? 1 : 0;
    both += f && v ? 1 : 0;
    const std::size_t x = i % w;
    const std::size_t y = i / w;
    if (f && !v && x > 0 && y > 0 && x + 1 < w && y + 1 < k.height && fast.mask[i - 1] != 0 &&
        fast.mask[i + 1] != 0 && fast.mask[i - w] != 0 && fast.mask[i + w] != 0) {
      ++holes;
    }
  }
  ASSERT_GT(both, k.pixels() / 4) << "the sphere fills much of the view";
  EXPECT_GT(double(both) / double(either), 0.99);
  EXPECT_EQ(holes, 0u) << "a seam between bands, or cracks";
}

// Prepared without the warp (RenderSettings::warp): no levels of detail held, the warp refused,
// the ray casters unchanged.
TEST(CpuRenderer, PreparedWithoutTheWarpRefusesItAndHoldsNoLevels) {
  lfr::lf::RenderSettings without;
  without.warp = false;
  const auto lean = lfr::lf::PreparedLightField::create(fixture().file, without).value();
  const auto full = lfr::lf::PreparedLightField::create(fixture().file).value();
  EXPECT_EQ(lean->warp_levels().bytes(), 0u);
  EXPECT_GT(full->warp_levels().bytes(), 0u);
  const auto renderer = CpuRenderer::create(lean).value();
  const auto k = intrinsics(32);
  const auto pose = view_from({0.2f, -0.4f, -1.0f}, 0.3f);
  Image view(k.pixels());
  EXPECT_EQ(renderer.render(k, pose, RenderMode::warp, view.buffers()).error(),
            lfr::lf::Error::unsupported_mode);
  Image fast(k.pixels());
  ASSERT_TRUE(renderer.render(k, pose, RenderMode::fast, view.buffers()));
  ASSERT_TRUE(CpuRenderer::create(full).value().render(k, pose, RenderMode::fast, fast.buffers()));
  EXPECT_EQ(view.rgb, fast.rgb);
  EXPECT_EQ(view.depth, fast.depth);
}

TEST(CpuRenderer, RefusesBuffersOfTheWrongSize) {
  const auto renderer = CpuRenderer::create(fixture().file).value();
  const auto k = intrinsics(32);
  Image wrong(k.pixels() - 1);
  EXPECT_EQ(
      renderer.render(k, view_from({0, 0, -1}, 0.4f), RenderMode::fast, wrong.buffers()).error(),
      lfr::lf::Error::invalid_argument);
  lfr::lf::Intrinsics bad = k;
  bad.fx = 0.0f;
  Image ok(k.pixels());
  EXPECT_FALSE(renderer.render(bad, view_from({0, 0, -1}, 0.4f), RenderMode::fast, ok.buffers()));
}

TEST(CpuRenderer, EmptySpansSkipOutputs) {
  const auto renderer = CpuRenderer::create(fixture().file).value();
  const auto k = intrinsics(16);
  std::vector<std::uint8_t> mask(k.pixels());
  ASSERT_TRUE(renderer.render(k, view_from({0, 0, -1}, 0.4f), RenderMode::fast, {{}, {}, mask}));
  EXPECT_EQ(mask[8 * 16 + 8], 255) << "the centre pixel sees the sphere";
  EXPECT_EQ(mask[0], 0) << "the corner does not";
}

TEST(CpuRenderer, LookingAwayRendersNothing) {
  const auto renderer = CpuRenderer::create(fixture().file).value();
  const auto k = intrinsics(16);
  const glm::vec3 c = fixture().file.info().centre;
  // Camera 0.4 m from the centre, looking away from it.
  const auto pose =
      lfr::lf::Pose::look_at(c + glm::vec3(0, 0, -0.4f), c + glm::vec3(0, 0, -1), {0, 1, 0});
  Image view(k.pixels());
  ASSERT_TRUE(renderer.render(k, pose, RenderMode::paper, view.buffers()));
  for (auto m : view.mask) {
    ASSERT_EQ(m, 0);
  }
}

TEST(RenderMode, NamesRoundTrip) {
  for (RenderMode m : lfr::all_values<RenderMode>()) {
    EXPECT_EQ(lfr::from_name<lfr::lf::RenderMode>(lfr::lf::name(m)), m);
  }
  EXPECT_FALSE(lfr::from_name<lfr::lf::RenderMode>("slow").has_value());
}

TEST(Pose, AxisAngleMatchesLookAtAndCameraCentre) {
  // A quarter turn about y: the model's +x axis points along the camera's -z... and back.
  const auto p = lfr::lf::Pose::from_axis_angle({0, 1.5707963f, 0}, {0, 0, 1});
  const glm::vec3 x = p.rotation * glm::vec3(1, 0, 0);
  EXPECT_NEAR(x.z, -1.0f, 1e-6f);
  EXPECT_NEAR(glm::length(p.rotation * p.camera_centre() + p.translation), 0.0f, 1e-6f);
  const auto q = lfr::lf::Pose::look_at({0, 0, -2}, {0, 0, 0}, {0, 1, 0});
  EXPECT_NEAR(glm::length(q.rotation * glm::vec3(0, 0, 0) + q.translation - glm::vec3(0, 0, 2)),
              0.0f, 1e-6f);
}

}  // namespace

namespace {

TEST(CpuRenderer, ThreadsRenderTheSameImageAsOne) {
  const auto one = CpuRenderer::create(fixture().file).value();
  lfr::lf::RenderSettings settings;
  settings.threads = 3;
  const auto three = CpuRenderer::create(fixture().file, settings).value();
  const auto k = intrinsics(48);
  for (RenderMode mode : {RenderMode::fast, RenderMode::warp}) {
    for (int v = 0; v < 5; ++v) {
      const auto pose = view_from({std::sin(float(v)), 0.3f, std::cos(float(v))}, 0.4f);
      Image a(k.pixels());
      Image b(k.pixels());
      ASSERT_TRUE(one.render(k, pose, mode, a.buffers()));
      ASSERT_TRUE(three.render(k, pose, mode, b.buffers()));
      EXPECT_EQ(a.rgb, b.rgb) << lfr::lf::name(mode) << " view " << v;
      EXPECT_EQ(a.depth, b.depth) << lfr::lf::name(mode) << " view " << v;
      EXPECT_EQ(a.mask, b.mask) << lfr::lf::name(mode) << " view " << v;
    }
  }
  lfr::lf::RenderSettings none;
  none.threads = 0;
  EXPECT_FALSE(CpuRenderer::create(fixture().file, none).has_value());
}

}  // namespace

namespace {

// The optimiser's call: candidates near the true pose score worse the further they are, the
// true pose scores zero, and every score is the one compare_view gives its rendered view.
TEST(CpuRenderer, RenderAndCompareRanksCandidatesByHowFarTheyAre) {
  const auto renderer = CpuRenderer::create(fixture().file).value();
  const auto k = intrinsics(48);
  const lfr::lf::Pose truth = view_from({0.3f, 0.2f, -1.0f}, 0.4f);
  Image observed(k.pixels());
  ASSERT_TRUE(renderer.render(k, truth, RenderMode::fast, observed.buffers()));
  const auto turned = [&](float degrees) {
    lfr::lf::Pose p = truth;
    const float a = degrees * 3.14159265f / 180.0f;
    const glm::mat3 yaw{std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a)};
    p.rotation = yaw * p.rotation;
    return p;
  };
  const auto moved = [&](float metres) {
    lfr::lf::Pose p = truth;
    p.translation.x += metres;
    return p;
  };
  const std::vector<lfr::lf::Pose> candidates{truth, turned(1.0f), turned(4.0f), moved(0.005f),
                                              moved(0.02f)};
  std::vector<lfr::lf::Dissimilarity> out(candidates.size());
  Image scratch(k.pixels());
  const lfr::lf::ObservedImage seen{observed.rgb, observed.depth, observed.mask};
  ASSERT_TRUE(
      renderer.render_and_compare(k, candidates, RenderMode::fast, seen, scratch.buffers(), out));
  EXPECT_EQ(out[0].score(), 0.0);
  EXPECT_GT(out[0].pixels, 300u);
  EXPECT_LT(out[1].score(), out[2].score());
  EXPECT_LT(out[3].score(), out[4].score());
  EXPECT_GT(out[1].score(), 0.0);
  EXPECT_GT(out[3].score(), 0.0);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    Image view(k.pixels());
    ASSERT_TRUE(renderer.render(k, candidates[i], RenderMode::fast, view.buffers()));
    const auto d = lfr::lf::compare_view(k, view.buffers(), seen).value();
    EXPECT_EQ(d.intensity_ssd, out[i].intensity_ssd) << i;
    EXPECT_EQ(d.depth_ssd, out[i].depth_ssd) << i;
    EXPECT_EQ(d.pixels, out[i].pixels) << i;
  }
  std::vector<lfr::lf::Dissimilarity> too_few(2);
  EXPECT_EQ(
      renderer.render_and_compare(k, candidates, RenderMode::fast, seen, scratch.buffers(), too_few)
          .error(),
      lfr::lf::Error::invalid_argument);
}

}  // namespace
