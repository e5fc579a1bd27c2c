// Depth registered into the colour camera, against the geometry worked out by hand.
#include "lfr/hal/sync/depth_registration.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

using lfr::hal::DepthRegistration;
using lfr::hal::RigCamera;
using lfr::hal::RigExtrinsics;

RigCamera camera(std::uint32_t w, std::uint32_t h, float f) {
  RigCamera c;
  c.width = w;
  c.height = h;
  c.intrinsics = {f, f, (float(w) - 1.0f) / 2.0f, (float(h) - 1.0f) / 2.0f};
  return c;
}

TEST(DepthRegistration, AnIdenticalCameraGetsTheSameDepth) {
  const RigCamera cam = camera(64, 48, 60.0f);
  const auto reg = DepthRegistration::create(cam, cam, {}).value();
  std::vector<float> depth(64 * 48);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    depth[i] = i % 7 == 0 ? 0.0f : 0.5f + 0.001f * float(i % 100);
  }
  std::vector<float> out(64 * 48, -1.0f);
  const auto stats = reg.register_depth(depth, out).value();
  for (std::size_t i = 0; i < depth.size(); ++i) {
    EXPECT_FLOAT_EQ(out[i], depth[i]) << i;
  }
  EXPECT_EQ(stats.written, stats.valid_in);
}

TEST(DepthRegistration, ABaselineShiftsAPlaneByFocalLengthTimesBaselineOverDepth) {
  // The colour camera 6 cm to the right of the ToF camera: x_rgb = x_tof - 0.06. A plane at
  // 1.2 m lands 60 * 0.06 / 1.2 = 3 pixels to the left.
  const RigCamera tof = camera(64, 48, 60.0f);
  RigExtrinsics e;
  e.translation = {-0.06f, 0.0f, 0.0f};
  const auto reg = DepthRegistration::create(tof, tof, e).value();
  std::vector<float> depth(64 * 48, 1.2f);
  std::vector<float> out(64 * 48);
  const auto stats = reg.register_depth(depth, out).value();
  for (std::uint32_t v = 0; v < 48; ++v) {
    for (std::uint32_t u = 0; u < 64; ++u) {
      const float z = out[v * 64 + u];
      if (u >= 61) {
        EXPECT_EQ(z, 0.0f) << u << "," << v << ": nothing lands right of the shifted edge";
      } else {
        EXPECT_FLOAT_EQ(z, 1.2f) << u << "," << v;
      }
    }
  }
  EXPECT_EQ(stats.projected, std::size_t{61} * 48);
}

TEST(DepthRegistration, TheNearerSurfaceHidesTheFartherWhereBothLand) {
  // u' = u + b f / z. With f = 60 and a baseline of +10 cm, a point at 1.0 m moves 6 px and
  // one at 0.5 m moves 12 px: ToF columns 10 (far) and 4 (near) both land on column 16, the
  // near one written first. With -10 cm, columns 10 (far) and 16 (near) land on 4, the far one
  // first. Either way the near one must win.
  const RigCamera tof = camera(32, 8, 60.0f);
  for (const float baseline : {0.1f, -0.1f}) {
    RigExtrinsics e;
    e.translation = {baseline, 0.0f, 0.0f};
    const auto reg = DepthRegistration::create(tof, tof, e).value();
    std::vector<float> depth(32 * 8, 0.0f);
    const std::size_t near_u = baseline > 0 ? 4 : 16;
    const std::size_t lands = baseline > 0 ? 16 : 4;
    depth[4 * 32 + 10] = 1.0f;
    depth[4 * 32 + near_u] = 0.5f;
    std::vector<float> out(32 * 8);
    const auto stats = reg.register_depth(depth, out).value();
    EXPECT_EQ(stats.valid_in, 2u);
    EXPECT_EQ(stats.projected, 2u);
    EXPECT_EQ(stats.written, 1u);
    EXPECT_FLOAT_EQ(out[4 * 32 + lands], 0.5f) << "baseline " << baseline;
  }
}

TEST(DepthRegistration, AHalfSizeDepthImageFillsTheColourImageWithoutHoles) {
  // The same field of view at half the size: each depth pixel covers 2x2 colour pixels
  // (nearest-pixel splatting left three in four empty). A step from 1.0 m to 0.8 m at depth
  // column 16 lands on colour columns 32 on.
  const RigCamera tof = camera(32, 24, 30.0f);
  const RigCamera colour = camera(64, 48, 60.0f);
  const auto reg = DepthRegistration::create(tof, colour, {}).value();
  std::vector<float> depth(32 * 24);
  for (std::size_t i = 0; i < depth.size(); ++i) {
    depth[i] = i % 32 < 16 ? 1.0f : 0.8f;
  }
  std::vector<float> out(64 * 48);
  const auto stats = reg.register_depth(depth, out).value();
  for (std::uint32_t v = 0; v < 48; ++v) {
    for (std::uint32_t u = 0; u < 64; ++u) {
      EXPECT_FLOAT_EQ(out[v * 64 + u], u < 32 ? 1.0f : 0.8f) << u << "," << v;
    }
  }
  EXPECT_EQ(stats.projected, depth.size());
  EXPECT_EQ(stats.written, out.size());
}

TEST(DepthRegistration, BadRigsAndBuffersAreRefused) {
  const RigCamera cam = camera(16, 16, 20.0f);
  RigExtrinsics mirror;
  mirror.rotation = {-1, 0, 0, 0, 1, 0, 0, 0, 1};  // a reflection, not a rotation
  EXPECT_FALSE(DepthRegistration::create(cam, cam, mirror));
  RigExtrinsics scaled;
  scaled.rotation = {2, 0, 0, 0, 2, 0, 0, 0, 2};
  EXPECT_FALSE(DepthRegistration::create(cam, cam, scaled));
  EXPECT_FALSE(DepthRegistration::create(RigCamera{}, cam, {}));
  const auto reg = DepthRegistration::create(cam, cam, {}).value();
  std::vector<float> depth(16 * 16, 1.0f);
  std::vector<float> small(10);
  EXPECT_FALSE(reg.register_depth(depth, small));
  EXPECT_FALSE(reg.register_depth(small, depth));
}

}  // namespace
