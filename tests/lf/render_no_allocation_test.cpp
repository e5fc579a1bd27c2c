// The light-field renderer allocates nothing per frame (runtime rule: no heap after start).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "lfr/lf/offline/acquisition.hpp"
#include "lfr/lf/offline/codec_encoder.hpp"
#include "lfr/lf/offline/mesh_rasteriser.hpp"
#include "lfr/lf/render/cpu_renderer.hpp"
#include "lfr/testing/allocation_guard.hpp"
#include "mesh_support.hpp"

namespace {

TEST(CpuRendererRealTime, HundredFramesInEveryModeAllocateNothing) {
  // init
  const auto mesh = lfr::testing::sphere_mesh({0, 0, 0}, 0.1f, 3);
  const auto acquired = lfr::testing::acquire_file(mesh, 2, 32);
  const auto& file = acquired->file();
  lfr::lf::RenderSettings settings;
  settings.threads = 2;  // the worker pool must not allocate per frame either
  const auto renderer = lfr::lf::CpuRenderer::create(file, settings).value();
  const lfr::lf::Intrinsics k{40.0f, 40.0f, 16.0f, 16.0f, 32, 32};
  std::vector<std::uint8_t> rgb(k.pixels() * 3);
  std::vector<float> depth(k.pixels());
  std::vector<std::uint8_t> mask(k.pixels());
  // One warm-up frame per mode belongs to init: the first wake-up of the worker threads may
  // allocate inside the C library or a sanitizer's interceptors (seen under ASan).
  for (auto mode : lfr::all_values<lfr::lf::RenderMode>()) {
    ASSERT_TRUE(renderer.render(k, lfr::lf::Pose::look_at({0, 0, -0.4f}, {0, 0, 0}, {0, 1, 0}),
                                mode, {rgb, depth, mask}));
  }
  // start
  lfr::testing::AllocationGuard guard;
  std::size_t covered = 0;
  for (int frame = 0; frame < 100; ++frame) {
    const float a = 0.06f * static_cast<float>(frame);
    const auto pose = lfr::lf::Pose::look_at({0.4f * std::sin(a), 0.1f, -0.4f * std::cos(a)},
                                             {0, 0, 0}, {0, 1, 0});
    for (auto mode : lfr::all_values<lfr::lf::RenderMode>()) {
      ASSERT_TRUE(renderer.render(k, pose, mode, {rgb, depth, mask}));
      covered += mask[16 * 32 + 16] != 0 ? 1 : 0;
    }
  }
  EXPECT_EQ(guard.allocations(), 0u) << "this thread: " << guard.this_thread_allocations();
  EXPECT_EQ(covered, 400u);

  // Batches of candidates compared with an observed view, as the optimiser asks for them.
  const std::vector<std::uint8_t> observed_rgb = rgb;
  const std::vector<float> observed_depth = depth;
  std::vector<lfr::lf::Pose> candidates;
  for (int i = 0; i < 8; ++i) {
    candidates.push_back(
        lfr::lf::Pose::look_at({0.01f * static_cast<float>(i), 0.1f, -0.4f}, {0, 0, 0}, {0, 1, 0}));
  }
  std::vector<lfr::lf::Dissimilarity> scores(candidates.size());
  lfr::testing::AllocationGuard batch_guard;
  for (int batch = 0; batch < 10; ++batch) {
    for (auto mode : {lfr::lf::RenderMode::fast, lfr::lf::RenderMode::warp}) {
      ASSERT_TRUE(renderer.render_and_compare(
          k, candidates, mode, {observed_rgb, observed_depth, {}}, {rgb, depth, mask}, scores));
    }
  }
  EXPECT_EQ(batch_guard.allocations(), 0u);
}

// bc1_bc4 sampled in its blocks (PreparedMaps::blocks) allocates nothing per frame either.
TEST(CpuRendererRealTime, FramesFromBlocksAllocateNothing) {
  if (!lfr::lf::can_encode(lfr::lf::Codec::bc1_bc4)) {
    GTEST_SKIP() << "this build has no bc1_bc4 encoder";
  }
  const auto mesh = lfr::testing::sphere_mesh({0, 0, 0}, 0.1f, 3);
  const auto acquired = lfr::testing::acquire_file(mesh, 2, 32, lfr::lf::Codec::bc1_bc4);
  lfr::lf::RenderSettings settings;
  settings.warp = false;
  const auto renderer = lfr::lf::CpuRenderer::create(acquired->file(), settings).value();
  const lfr::lf::Intrinsics k{40.0f, 40.0f, 16.0f, 16.0f, 32, 32};
  std::vector<std::uint8_t> rgb(k.pixels() * 3);
  std::vector<float> depth(k.pixels());
  std::vector<std::uint8_t> mask(k.pixels());
  const auto pose = lfr::lf::Pose::look_at({0.1f, 0.1f, -0.4f}, {0, 0, 0}, {0, 1, 0});
  const std::array modes{lfr::lf::RenderMode::naive, lfr::lf::RenderMode::paper,
                         lfr::lf::RenderMode::fast};
  for (auto mode : modes) {  // init, as above
    ASSERT_TRUE(renderer.render(k, pose, mode, {rgb, depth, mask}));
  }
  lfr::testing::AllocationGuard guard;
  std::size_t covered = 0;
  for (int frame = 0; frame < 20; ++frame) {
    for (auto mode : modes) {
      ASSERT_TRUE(renderer.render(k, pose, mode, {rgb, depth, mask}));
      covered += mask[16 * 32 + 16] != 0 ? 1 : 0;
    }
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(covered, 60u);
}

TEST(MeshRasteriserRealTime, FramesAllocateNothing) {
  const auto mesh = lfr::testing::sphere_mesh({0, 0, 0}, 0.1f, 3);
  auto raster = lfr::lf::MeshRasteriser::create(mesh, 64, 48, 2).value();
  const lfr::lf::Intrinsics k{60.0f, 60.0f, 32.0f, 24.0f, 64, 48};
  std::vector<std::uint8_t> rgb(k.pixels() * 3);
  std::vector<float> depth(k.pixels());
  std::vector<std::uint8_t> mask(k.pixels());
  lfr::testing::AllocationGuard guard;
  std::size_t covered = 0;
  for (int frame = 0; frame < 50; ++frame) {
    const float a = 0.1f * static_cast<float>(frame);
    const auto pose = lfr::lf::Pose::look_at({0.4f * std::sin(a), 0.1f, -0.4f * std::cos(a)},
                                             {0, 0, 0}, {0, 1, 0});
    ASSERT_TRUE(raster.render(k, pose, {rgb, depth, mask}, 1 + frame % 2));
    covered += mask[24 * 64 + 32] != 0 ? 1 : 0;
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(covered, 50u);
}

}  // namespace
