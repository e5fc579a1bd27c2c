// The PnP + RANSAC initialiser allocates nothing per solve (runtime rule: no heap after
// start), whatever the data: outliers, noise, failures.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "lfr/recog/pose/pnp.hpp"
#include "lfr/testing/allocation_guard.hpp"
#include "pnp_scenes.hpp"

namespace pnp_no_allocation_test {
namespace {

TEST(PnpRealTime, SolvesAllocateNothing) {
  // init: 200 scenes of 20 to 150 correspondences, 0 to 60 % outliers, up to 1 px of noise,
  // every fifth coplanar, and every tenth pure noise (a no_match).
  std::mt19937 rng(1);
  std::vector<lfr::testing::pnp::Scene> scenes;
  for (int i = 0; i < 200; ++i) {
    lfr::testing::pnp::SceneSpec spec;
    spec.points = 20 + static_cast<std::size_t>(i * 13 % 131);
    spec.outlier_ratio = i % 10 == 9 ? 1.0 : 0.1 * (i % 7);
    spec.noise_px = 0.25f * static_cast<float>(i % 5);
    spec.coplanar = i % 5 == 4;
    scenes.push_back(lfr::testing::pnp::make_scene(rng, spec));
  }
  auto pnp = lfr::recog::PnpRansac::create(256).value();
  const lfr::lf::Intrinsics k = lfr::testing::pnp::vga_camera();
  // start
  lfr::testing::AllocationGuard guard;
  int solved = 0;
  for (const auto& s : scenes) {
    solved += pnp.solve(s.object, s.image, k) ? 1 : 0;
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GE(solved, 170);
}

}  // namespace
}  // namespace pnp_no_allocation_test
