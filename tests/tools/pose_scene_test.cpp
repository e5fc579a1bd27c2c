// The test scenes of lfr eval pose and its error measures: a scene is what the ground-truth
// rasteriser draws at the true pose (less the occluders), its pose is uniform where it
// should be, every effect does what it says and nothing else, and the errors give known
// answers on known poses.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>
#include <numbers>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "../lf/mesh_support.hpp"
#include "contact_sheet.hpp"
#include "lfr/lf/offline/mesh_rasteriser.hpp"
#include "lfr/testing/data_required.hpp"
#include "median.hpp"
#include "mesh_loader.hpp"
#include "pose_error.hpp"
#include "pose_scene.hpp"

namespace pose_scene_test {
namespace {

using lfr::tools::PoseScene;
using lfr::tools::PoseSceneGenerator;
using lfr::tools::SceneObject;
using lfr::tools::SceneOptions;

const std::string kData = LFR_DATA_DIR;

// A cube of half-size `half` around the origin, each vertex coloured by its position
// (0.2 .. 0.8: far from clipping, so noise and lighting are measurable on it).
lfr::lf::Mesh cube_mesh(float half) {
  lfr::lf::Mesh m;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 corner((i & 1) != 0 ? 1.0f : -1.0f, (i & 2) != 0 ? 1.0f : -1.0f,
                           (i & 4) != 0 ? 1.0f : -1.0f);
    m.positions.push_back(half * corner);
    m.colours.push_back(0.5f + 0.3f * corner);
  }
  m.triangles = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                 {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  m.triangle_materials.assign(m.triangles.size(), 0);
  m.materials.push_back({});
  return m;
}

SceneObject object_of(lfr::lf::Mesh mesh, const std::string& name) {
  const auto sphere = mesh.bounding_sphere();
  return {std::move(mesh), name, sphere};
}

std::vector<SceneObject> cube_and_ball() {
  std::vector<SceneObject> objects;
  objects.push_back(object_of(cube_mesh(0.04f), "cube"));
  objects.push_back(object_of(lfr::testing::sphere_mesh({0.01f, -0.02f, 0.0f}, 0.05f, 3), "ball"));
  return objects;
}

std::vector<std::string> photos() {
  return {kData + "/sift/box_in_scene.png", kData + "/sift/roofs1.jpg", kData + "/rgbd/1.png"};
}

PoseSceneGenerator generator(const SceneOptions& o, const std::vector<std::string>& bg = {}) {
  auto g = PoseSceneGenerator::create(cube_and_ball(), bg, o);
  EXPECT_TRUE(g.has_value()) << (g ? "" : g.error());
  return std::move(*g);
}

// What the rasteriser alone draws at the scene's true pose.
lfr::lf::ViewImage rasterise(const PoseSceneGenerator& g, const PoseScene& s) {
  const auto& mesh = g.objects()[s.class_id].mesh;
  auto r = lfr::lf::MeshRasteriser::create(mesh, s.k.width, s.k.height).value();
  lfr::lf::ViewImage out(s.k.pixels());
  EXPECT_TRUE(r.render(s.k, s.truth, out.buffers()).has_value());
  return out;
}

std::size_t count(const std::vector<std::uint8_t>& mask) {
  return static_cast<std::size_t>(std::count(mask.begin(), mask.end(), 255));
}

bool in_roi(const std::array<int, 4>& roi, double x, double y) {
  return x >= roi[0] && y >= roi[1] && x < roi[0] + roi[2] && y < roi[1] + roi[3];
}

glm::vec3 sphere_centre_in_camera(const PoseSceneGenerator& g, const PoseScene& s) {
  return s.truth.rotation * g.objects()[s.class_id].sphere.centre + s.truth.translation;
}

TEST(PoseScene, MaskIsWhereTheRasterisedObjectIsSeen) {
  PoseSceneGenerator g = generator({});
  for (int i = 0; i < 10; ++i) {
    const PoseScene s = g.next().value();
    const auto truth = rasterise(g, s);
    ASSERT_EQ(s.mask, truth.mask) << "scene " << i;
    EXPECT_EQ(s.rgb, truth.rgb) << "scene " << i;  // black background, no effects
    EXPECT_TRUE(s.depth.empty());
    EXPECT_EQ(s.occluded_fraction, 0.0f);
  }
}

TEST(PoseScene, RoiHoldsTheMaskAndTheProjectedCentre) {
  SceneOptions o;
  o.occlusion = 0.3f;
  PoseSceneGenerator g = generator(o);
  for (int i = 0; i < 30; ++i) {
    const PoseScene s = g.next().value();
    const auto full = rasterise(g, s);
    const auto w = static_cast<int>(s.k.width);
    int left = w;
    int top = static_cast<int>(s.k.height);
    int right = -1;
    int bottom = -1;
    for (std::size_t p = 0; p < full.mask.size(); ++p) {
      const int x = static_cast<int>(p) % w;
      const int y = static_cast<int>(p) / w;
      if (s.mask[p] != 0) {
        ASSERT_NE(full.mask[p], 0) << "a visible pixel outside the silhouette";
        ASSERT_TRUE(in_roi(s.roi, x, y));
      }
      if (full.mask[p] != 0) {
        left = std::min(left, x);
        top = std::min(top, y);
        right = std::max(right, x);
        bottom = std::max(bottom, y);
      }
    }
    // The ROI is the full silhouette's box, occluded pixels included.
    EXPECT_EQ(s.roi, (std::array<int, 4>{left, top, right - left + 1, bottom - top + 1}));
    const glm::vec3& t = s.truth.translation;
    EXPECT_TRUE(in_roi(s.roi, s.k.fx * t.x / t.z + s.k.cx, s.k.fy * t.y / t.z + s.k.cy));
  }
}

// The bounding sphere's whole outline projects inside the pixel centres of the frame, and
// over many scenes the object is seen all over the frame, not only in its middle.
TEST(PoseScene, BoundingSphereIsInsideTheFrameAnywhere) {
  SceneOptions o;
  o.width = 160;
  o.height = 120;
  o.k = {131.25f, 131.25f, 79.5f, 59.5f, 160, 120};
  PoseSceneGenerator g = generator(o);
  float min_u = 1e9f;
  float max_u = -1e9f;
  float min_v = 1e9f;
  float max_v = -1e9f;
  for (int i = 0; i < 300; ++i) {
    const PoseScene s = g.next().value();
    const glm::vec3 c = sphere_centre_in_camera(g, s);
    const float r = g.objects()[s.class_id].sphere.radius;
    const float d = glm::length(c);
    EXPECT_GE(d, 4.0f * r * 0.9999f);
    EXPECT_LE(d, 10.0f * r * 1.0001f);
    // Tangent points of the sphere seen from the camera, projected.
    const glm::vec3 axis = c / d;
    const glm::vec3 u = glm::normalize(glm::cross(axis, glm::vec3(1, 0, 0)));
    const glm::vec3 v = glm::cross(axis, u);
    for (int a = 0; a < 36; ++a) {
      const float angle = float(a) * 2.0f * std::numbers::pi_v<float> / 36.0f;
      const glm::vec3 p =
          c * (1.0f - r * r / (d * d)) +
          r * std::sqrt(1.0f - r * r / (d * d)) * (std::cos(angle) * u + std::sin(angle) * v);
      const float px = s.k.fx * p.x / p.z + s.k.cx;
      const float py = s.k.fy * p.y / p.z + s.k.cy;
      ASSERT_GE(px, -1e-3f);
      ASSERT_LE(px, float(o.width - 1) + 1e-3f);
      ASSERT_GE(py, -1e-3f);
      ASSERT_LE(py, float(o.height - 1) + 1e-3f);
    }
    const float cu = s.k.fx * c.x / c.z + s.k.cx;
    const float cv = s.k.fy * c.y / c.z + s.k.cy;
    min_u = std::min(min_u, cu);
    max_u = std::max(max_u, cu);
    min_v = std::min(min_v, cv);
    max_v = std::max(max_v, cv);
  }
  // At 10 radii the sphere may sit within about 15 % of the frame's edges.
  EXPECT_LT(min_u, 0.3f * float(o.width));
  EXPECT_GT(max_u, 0.7f * float(o.width));
  EXPECT_LT(min_v, 0.3f * float(o.height));
  EXPECT_GT(max_v, 0.7f * float(o.height));
}

SceneOptions everything_on(std::uint64_t seed) {
  SceneOptions o;
  o.clutter = true;
  o.occlusion = 0.3f;
  o.lighting = true;
  o.noise = true;
  o.depth = true;
  o.seed = seed;
  return o;
}

TEST(PoseScene, SameSeedSameBytesOtherSeedOtherScenes) {
  LFR_NEED_DATA(photos().front());
  PoseSceneGenerator a = generator(everything_on(7), photos());
  PoseSceneGenerator b = generator(everything_on(7), photos());
  PoseSceneGenerator c = generator(everything_on(8), photos());
  for (int i = 0; i < 3; ++i) {
    const PoseScene sa = a.next().value();
    const PoseScene sb = b.next().value();
    const PoseScene sc = c.next().value();
    EXPECT_EQ(sa.rgb, sb.rgb);
    EXPECT_EQ(sa.depth, sb.depth);
    EXPECT_EQ(sa.mask, sb.mask);
    EXPECT_EQ(sa.roi, sb.roi);
    EXPECT_EQ(sa.truth.rotation, sb.truth.rotation);
    EXPECT_EQ(sa.truth.translation, sb.truth.translation);
    EXPECT_NE(sa.rgb, sc.rgb);
    EXPECT_NE(sa.truth.translation, sc.truth.translation);
  }
}

TEST(PoseScene, OcclusionCoversAboutTheAskedFraction) {
  SceneOptions o;
  o.occlusion = 0.3f;
  o.depth = true;
  PoseSceneGenerator g = generator(o);
  for (int i = 0; i < 20; ++i) {
    const PoseScene s = g.next().value();
    const auto full = rasterise(g, s);
    const double seen = double(count(s.mask)) / double(count(full.mask));
    EXPECT_NEAR(s.occluded_fraction, 1.0 - seen, 1e-6);
    EXPECT_GE(s.occluded_fraction, 0.25f) << "scene " << i;
    EXPECT_LE(s.occluded_fraction, 0.35f) << "scene " << i;
    // Occluders are in front of the whole object.
    const float nearest =
        *std::min_element(full.depth.begin(), full.depth.end(),
                          [](float x, float y) { return (x > 0 ? x : 1e9f) < (y > 0 ? y : 1e9f); });
    for (std::size_t p = 0; p < s.mask.size(); ++p) {
      if (full.mask[p] != 0 && s.mask[p] == 0) {
        ASSERT_LT(s.depth[p], nearest);
        ASSERT_GT(s.depth[p], 0.0f);
      }
    }
  }
}

TEST(PoseScene, OcclusionMeetsLowAndHighTargets) {
  for (const float target : {0.05f, 0.1f, 0.6f, 0.9f}) {
    SceneOptions o;
    o.occlusion = target;
    PoseSceneGenerator g = generator(o);
    for (int i = 0; i < 8; ++i) {
      const PoseScene s = g.next().value();
      EXPECT_NEAR(s.occluded_fraction, target, 0.05f) << "target " << target << ", scene " << i;
      EXPECT_GT(count(s.mask), 0U);
    }
  }
}

TEST(PoseScene, LightingChangesPixelsButNotTheMask) {
  SceneOptions plain;
  SceneOptions lit;
  lit.lighting = true;
  PoseSceneGenerator a = generator(plain);
  PoseSceneGenerator b = generator(lit);
  for (int i = 0; i < 5; ++i) {
    const PoseScene sa = a.next().value();
    const PoseScene sb = b.next().value();
    EXPECT_EQ(sa.mask, sb.mask);
    EXPECT_EQ(sa.roi, sb.roi);
    EXPECT_NE(sa.rgb, sb.rgb);
  }
}

// The difference of a noisy and a clean scene of the same seed, over pixels valid in both.
TEST(PoseScene, NoiseHasTheModelledSigmas) {
  SceneOptions clean;
  clean.depth = true;
  SceneOptions noisy = clean;
  noisy.noise = true;
  PoseSceneGenerator a = generator(clean);
  PoseSceneGenerator b = generator(noisy);
  double rgb_sq = 0;
  double rgb_n = 0;
  double z_sq = 0;
  double z_n = 0;
  for (int i = 0; i < 5; ++i) {
    const PoseScene sa = a.next().value();
    const PoseScene sb = b.next().value();
    ASSERT_EQ(sa.mask, sb.mask);
    for (std::size_t p = 0; p < sa.mask.size(); ++p) {
      if (sa.mask[p] == 0) {
        continue;
      }
      for (int c = 0; c < 3; ++c) {
        const double d = double(sb.rgb[p * 3 + std::size_t(c)]) - sa.rgb[p * 3 + std::size_t(c)];
        rgb_sq += d * d;
        rgb_n += 1;
      }
      if (sb.depth[p] > 0) {
        const double z = sa.depth[p];
        const double d = (sb.depth[p] - z) / (1e-3 * z * z);
        z_sq += d * d;
        z_n += 1;
      }
    }
  }
  EXPECT_NEAR(std::sqrt(rgb_sq / rgb_n), 3.0, 0.25);
  EXPECT_NEAR(std::sqrt(z_sq / z_n), 1.0, 0.1);
}

TEST(PoseScene, DepthNoiseOnAFlatWall) {
  constexpr std::uint32_t kW = 300;
  constexpr std::uint32_t kH = 200;
  constexpr float kZ = 1.5f;
  std::vector<float> depth(std::size_t{kW} * kH, kZ);
  lfr::tools::add_depth_noise(depth, kW, kH, 3);
  double sum = 0;
  double sq = 0;
  std::size_t valid = 0;
  for (const float z : depth) {
    if (z > 0) {
      sum += z;
      sq += double(z - kZ) * double(z - kZ);
      ++valid;
    }
  }
  const double dropped = 1.0 - double(valid) / double(depth.size());
  EXPECT_NEAR(dropped, 0.01, 0.003);
  EXPECT_NEAR(sum / double(valid), kZ, 1e-4);
  EXPECT_NEAR(std::sqrt(sq / double(valid)), 1e-3 * kZ * kZ, 0.05 * 1e-3 * kZ * kZ);
}

// A step from 1 m to 2 m: the far side's pixel next to it goes, the near side stays.
TEST(PoseScene, DepthNoiseRemovesTheFlyingPixelsOfAStep) {
  constexpr std::uint32_t kW = 40;
  constexpr std::uint32_t kH = 200;
  std::vector<float> depth(std::size_t{kW} * kH);
  for (std::uint32_t y = 0; y < kH; ++y) {
    for (std::uint32_t x = 0; x < kW; ++x) {
      depth[y * kW + x] = x < 20 ? 1.0f : 2.0f;
    }
  }
  lfr::tools::add_depth_noise(depth, kW, kH, 5);
  int near_valid = 0;
  for (std::uint32_t y = 0; y < kH; ++y) {
    EXPECT_EQ(depth[y * kW + 20], 0.0f);
    near_valid += depth[y * kW + 19] > 0 ? 1 : 0;
  }
  EXPECT_GT(near_valid, int(kH) * 95 / 100);
}

// Over 2000 scenes the rotation's mean is the zero matrix and its angle follows the Haar
// measure's (theta - sin theta) / pi (Kolmogorov-Smirnov at about the 1 % level).
TEST(PoseScene, RotationsAreUniform) {
  SceneOptions o;
  o.width = 32;
  o.height = 24;
  o.k = {26.25f, 26.25f, 15.5f, 11.5f, 32, 24};
  PoseSceneGenerator g = generator(o);
  constexpr int kN = 2000;
  glm::mat3 sum(0.0f);
  std::vector<double> angles;
  const lfr::lf::Pose identity;
  for (int i = 0; i < kN; ++i) {
    const PoseScene s = g.next().value();
    sum += s.truth.rotation;
    angles.push_back(lfr::tools::rotation_error_deg(identity, s.truth) * std::numbers::pi / 180.0);
  }
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(sum[c][r] / float(kN), 0.0f, 0.05f);
    }
  }
  std::sort(angles.begin(), angles.end());
  double ks = 0;
  for (int i = 0; i < kN; ++i) {
    const double theta = angles[std::size_t(i)];
    const double cdf = (theta - std::sin(theta)) / std::numbers::pi;
    ks = std::max({ks, std::abs(cdf - double(i) / kN), std::abs(cdf - double(i + 1) / kN)});
  }
  EXPECT_LT(ks, 1.63 / std::sqrt(double(kN)));
}

TEST(PoseScene, RefusesWhatItCannotDraw) {
  const SceneOptions o;
  EXPECT_FALSE(PoseSceneGenerator::create({}, {}, o).has_value());
  auto missing = PoseSceneGenerator::create(cube_and_ball(), {"/nonexistent/photo.png"}, o);
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().find("/nonexistent/photo.png"), std::string::npos);
  SceneOptions clutter;
  clutter.clutter = true;
  EXPECT_FALSE(PoseSceneGenerator::create(cube_and_ball(), {}, clutter).has_value());
  SceneOptions near;
  near.min_distance_radii = 1.5f;
  EXPECT_FALSE(PoseSceneGenerator::create(cube_and_ball(), {}, near).has_value());
  SceneOptions occluded;
  occluded.occlusion = 0.95f;
  EXPECT_FALSE(PoseSceneGenerator::create(cube_and_ball(), {}, occluded).has_value());
}

// With clutter the object's pixels are still exactly the rendering's, the rest comes from
// a photograph, and with depth the background lies behind the object.
TEST(PoseScene, ClutterPutsAPhotographBehindTheObject) {
  LFR_NEED_DATA(photos().front());
  SceneOptions o;
  o.clutter = true;
  o.depth = true;
  PoseSceneGenerator g = generator(o, photos());
  for (int i = 0; i < 5; ++i) {
    const PoseScene s = g.next().value();
    const auto full = rasterise(g, s);
    const float far =
        glm::length(sphere_centre_in_camera(g, s)) + g.objects()[s.class_id].sphere.radius;
    std::size_t lit = 0;
    for (std::size_t p = 0; p < s.mask.size(); ++p) {
      if (s.mask[p] != 0) {
        ASSERT_EQ(s.depth[p], full.depth[p]);
        ASSERT_EQ(s.rgb[p * 3], full.rgb[p * 3]);
      } else {
        ASSERT_GT(s.depth[p], far);
        lit += s.rgb[p * 3] + s.rgb[p * 3 + 1] + s.rgb[p * 3 + 2] > 0 ? 1 : 0;
      }
    }
    EXPECT_GT(double(lit), 0.5 * double(s.mask.size() - count(s.mask)));
  }
}

// The real duck with everything on: the invariants hold, a contact sheet of the scenes
// with their poses drawn can be written, and how long a scene takes is printed.
TEST(PoseSceneData, DuckScenesWithEverythingOn) {
  const std::string duck = kData + "/models/duck/duck.obj";
  LFR_NEED_DATA(duck);
  LFR_NEED_DATA(photos().front());
  auto mesh = lfr::tools::load_mesh(duck, 1.0f);
  ASSERT_TRUE(mesh.has_value()) << mesh.error();
  std::vector<SceneObject> objects;
  objects.push_back(object_of(std::move(*mesh), "duck"));
  SceneOptions o = everything_on(11);
  o.depth = false;
  auto g = PoseSceneGenerator::create(std::move(objects), photos(), o).value();
  std::vector<double> ms;
  std::vector<PoseScene> scenes;
  for (int i = 0; i < 20; ++i) {
    const auto start = std::chrono::steady_clock::now();
    PoseScene s = g.next().value();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
    EXPECT_GE(s.occluded_fraction, 0.25f);
    EXPECT_LE(s.occluded_fraction, 0.35f);
    EXPECT_GT(count(s.mask), 0U);
    scenes.push_back(std::move(s));
  }
  std::printf("duck scene, 640x480, clutter + occlusion 0.3 + lighting + noise: median %.1f ms\n",
              lfr::tools::median(ms));
  std::vector<lfr::tools::ContactTile> tiles;
  const auto& sphere = g.objects()[0].sphere;
  for (PoseScene& s : scenes) {
    ASSERT_TRUE(lfr::tools::draw_pose_overlay(s.rgb, s.k, s.truth, sphere.radius, {255, 255, 0},
                                              sphere.centre)
                    .has_value());
    tiles.push_back({s.k.width, s.k.height, s.rgb, "occl " + std::to_string(s.occluded_fraction)});
  }
  const auto path = std::filesystem::temp_directory_path() / "lfr_pose_scene_duck_sheet.png";
  ASSERT_TRUE(lfr::tools::write_contact_sheet(path.string(), tiles, 5, 256).has_value());
  const cv::Mat sheet = cv::imread(path.string());
  constexpr int kSheetWidth = 5 * (256 + 2);  // five tiles and their gaps
  constexpr int kTileRows = 4 * 192;          // four rows of 4:3 tiles, captions below
  EXPECT_EQ(sheet.cols, kSheetWidth);
  EXPECT_GT(sheet.rows, kTileRows);
  std::filesystem::remove(path);
}

TEST(PoseSceneContactSheet, OverlayDrawsAxesAndOutline) {
  const lfr::lf::Intrinsics k{100.0f, 100.0f, 49.5f, 49.5f, 100, 100};
  std::vector<std::uint8_t> rgb(k.pixels() * 3, 0);
  const lfr::lf::Pose pose{glm::mat3(1.0f), {0.0f, 0.0f, 1.0f}};
  ASSERT_TRUE(lfr::tools::draw_pose_overlay(rgb, k, pose, 0.2f, {255, 255, 0}).has_value());
  // The x axis runs right from the centre (red), the y axis down (green).
  const auto at = [&](int x, int y, int c) {
    return rgb[(std::size_t(y) * 100 + std::size_t(x)) * 3 + std::size_t(c)];
  };
  EXPECT_GT(at(60, 50, 0), 200);
  EXPECT_LT(at(60, 50, 1), 60);
  EXPECT_GT(at(50, 60, 1), 200);
  // The sphere's outline, about 20.4 px around the centre, left of it (yellow).
  EXPECT_GT(at(50 - 20, 50, 0), 100);
  EXPECT_GT(at(50 - 20, 50, 1), 100);
  std::vector<std::uint8_t> small(10);
  EXPECT_FALSE(lfr::tools::draw_pose_overlay(small, k, pose, 0.2f, {255, 0, 0}).has_value());
}

TEST(PoseSceneContactSheet, RefusesBadTiles) {
  std::vector<std::uint8_t> pixels(12, 0);
  const std::vector<lfr::tools::ContactTile> tiles{{2, 2, pixels, "a"}, {3, 2, pixels, "b"}};
  EXPECT_FALSE(lfr::tools::write_contact_sheet("/tmp/x.png", {}, 2).has_value());
  EXPECT_FALSE(lfr::tools::write_contact_sheet("/tmp/lfr_bad_tiles.png", tiles, 2).has_value());
  const std::vector<lfr::tools::ContactTile> good{{2, 2, pixels, "a"}};
  EXPECT_FALSE(lfr::tools::write_contact_sheet("/nonexistent/dir/x.png", good, 1).has_value());
}

// ----- pose errors -----

lfr::lf::Pose rotated(const glm::vec3& axis, float degrees, const glm::vec3& t = {}) {
  return lfr::lf::Pose::from_axis_angle(glm::normalize(axis) * glm::radians(degrees), t);
}

TEST(PoseError, KnownRotationAndTranslation) {
  const lfr::lf::Pose a = rotated({1, 2, 3}, 30.0f, {0.1f, 0.2f, 0.3f});
  lfr::lf::Pose b = a;
  b.rotation = a.rotation * rotated({-2, 1, 0.5f}, 10.0f).rotation;
  b.translation += glm::vec3(0.003f, -0.004f, 0.0f);
  EXPECT_NEAR(lfr::tools::rotation_error_deg(a, b), 10.0, 1e-3);
  EXPECT_NEAR(lfr::tools::rotation_error_deg(b, a), 10.0, 1e-3);
  EXPECT_NEAR(lfr::tools::translation_error_m(a, b), 0.005, 1e-6);
  EXPECT_NEAR(lfr::tools::rotation_error_deg(a, a), 0.0, 1e-3);
  EXPECT_NEAR(lfr::tools::rotation_error_deg({}, rotated({0, 1, 0}, 179.9f)), 179.9, 1e-2);
  EXPECT_NEAR(lfr::tools::rotation_error_deg({}, rotated({0, 1, 0}, 0.01f)), 0.01, 1e-4);
}

TEST(PoseError, AddOfTheTruthIsZeroAndOfAShiftIsTheShift) {
  const auto points = lfr::tools::sample_model_points(cube_mesh(0.05f), 500, 1);
  ASSERT_EQ(points.size(), 500U);
  const lfr::lf::Pose truth = rotated({1, 1, 0}, 40.0f, {0, 0, 0.5f});
  EXPECT_NEAR(lfr::tools::add_error(truth, truth, points), 0.0, 1e-9);
  EXPECT_NEAR(lfr::tools::adds_error(truth, truth, points), 0.0, 1e-9);
  lfr::lf::Pose shifted = truth;
  shifted.translation.x += 0.01f;
  EXPECT_NEAR(lfr::tools::add_error(shifted, truth, points), 0.01, 1e-6);
}

// A sphere turned about its centre looks the same: ADD-S sees no error, ADD does.
TEST(PoseError, AddsForgivesTheSymmetriesOfASphere) {
  const glm::vec3 centre(0.02f, 0.0f, -0.01f);
  const auto points =
      lfr::tools::sample_model_points(lfr::testing::sphere_mesh(centre, 0.05f, 4), 4000, 2);
  const lfr::lf::Pose truth{glm::mat3(1.0f), {0, 0, 0.6f}};
  lfr::lf::Pose turned = rotated({0.3f, 1, 0.2f}, 70.0f);
  turned.translation = truth.translation + centre - turned.rotation * centre;
  const double adds = lfr::tools::adds_error(turned, truth, points);
  const double add = lfr::tools::add_error(turned, truth, points);
  EXPECT_LT(adds, 0.002);  // about the spacing of 2000 points on the sphere
  EXPECT_GT(add, 0.03);
}

TEST(PoseError, SamplesAreOnTheSurfaceByArea) {
  // Two triangles of areas 1 and 3 (m^2) in the plane z = 0.
  lfr::lf::Mesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {10, 0, 0}, {13, 0, 0}, {10, 2, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  m.triangle_materials = {0, 0};
  m.materials.push_back({});
  const auto points = lfr::tools::sample_model_points(m, 20000, 3);
  const auto big =
      std::count_if(points.begin(), points.end(), [](const glm::vec3& p) { return p.x >= 10.0f; });
  EXPECT_NEAR(double(big) / 20000.0, 0.75, 0.015);
  for (const glm::vec3& p : points) {
    ASSERT_EQ(p.z, 0.0f);
    if (p.x < 10.0f) {
      ASSERT_LE(p.x / 2.0f + p.y, 1.0f + 1e-5f);  // inside the first triangle
    }
  }
  EXPECT_EQ(lfr::tools::sample_model_points(m, 10, 3), lfr::tools::sample_model_points(m, 10, 3));
  EXPECT_TRUE(lfr::tools::sample_model_points(lfr::lf::Mesh{}, 10, 3).empty());
}

TEST(PoseError, SummaryOfKnownLists) {
  lfr::tools::PoseErrorSummary s;
  // 20 scenes: rotation errors 1 .. 20 degrees, translations 1 .. 20 mm, times 1 .. 20 ms;
  // every fourth has the wrong class; ADD 0.001 x i against a 0.105 m diameter (ADD below
  // a tenth of it for i <= 10).
  for (int i = 1; i <= 20; ++i) {
    s.add(i % 4 != 0, 0.001 * i, 0.105, double(i), 0.001 * i, double(i));
  }
  const auto st = s.stats();
  EXPECT_EQ(st.n, 20U);
  EXPECT_DOUBLE_EQ(st.class_accuracy, 0.75);
  EXPECT_DOUBLE_EQ(st.add_01d, 8.0 / 20.0);       // 1 .. 10 less 4 and 8
  EXPECT_DOUBLE_EQ(st.rot_err_deg_median, 11.0);  // the upper median
  EXPECT_DOUBLE_EQ(st.rot_err_deg_p95, 19.0);     // nearest rank: ceil(0.95 x 20) = 19th
  EXPECT_NEAR(st.trans_err_mm_median, 11.0, 1e-9);
  EXPECT_DOUBLE_EQ(st.ms_p50, 11.0);
  EXPECT_DOUBLE_EQ(st.ms_p99, 20.0);
  const auto j = s.to_json();
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) {
    keys.push_back(key);
  }
  EXPECT_EQ(keys, (std::vector<std::string>{"n", "class_accuracy", "add_01d", "rot_err_deg_median",
                                            "rot_err_deg_p95", "trans_err_mm_median", "ms_p50",
                                            "ms_p99"}));
  EXPECT_EQ(j["n"], 20);
  EXPECT_DOUBLE_EQ(j["rot_err_deg_p95"].get<double>(), 19.0);
  EXPECT_EQ(lfr::tools::PoseErrorSummary{}.stats().n, 0U);
  EXPECT_DOUBLE_EQ(lfr::tools::percentile({5.0, 1.0, 3.0}, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(lfr::tools::percentile({5.0, 1.0, 3.0}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(lfr::tools::percentile({5.0, 1.0, 3.0}, 1.0), 5.0);
}

}  // namespace
}  // namespace pose_scene_test
