// The depth alignment: the object's surface gathered from its light field's renders (points
// on the true mesh, normals outwards, nearest-point lookups against brute force), and ICP
// recovering known poses from starts tens of degrees off on frames rendered from the mesh
// (up to the turn about the shape's axis, which only the texture shows).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "pose/contour_alignment.hpp"
#include "pose/depth_alignment.hpp"
#include "pose/recogniser_state.hpp"
#include "pose/six_dof.hpp"
#include "pose/surface_model.hpp"
#include "recognition_fixture.hpp"

namespace {

using lfr::recog::detail::SurfaceModel;
using lfr::recog::detail::SurfacePoint;
using lfr::testing::rotation_of;

// The two spheres of the fixture's object (recognition_fixture.hpp).
constexpr glm::vec3 kCentreA{0.0f, 0.0f, 0.0f};
constexpr float kRadiusA = 0.04f;
constexpr glm::vec3 kCentreB{0.035f, 0.02f, 0.0f};
constexpr float kRadiusB = 0.025f;

// Every database view rendered at 64 pixels, as the recogniser does at create().
const SurfaceModel& surface() {
  static const SurfaceModel model = [] {
    auto& fx = lfr::testing::shared_recognition_fixture();
    const auto& object = fx.database.objects()[0];
    SurfaceModel m(object.centre, object.radius);
    lfr::lf::ViewImage image(64 * 64);
    for (const auto& v : fx.database.views()) {
      const float q = 64.0f / float(std::max(v.k.width, v.k.height));
      const lfr::lf::Intrinsics k{v.k.fx * q, v.k.fy * q, v.k.cx * q, v.k.cy * q, 64, 64};
      fx.synthesiser->render(k, v.pose, image.buffers()).value();
      m.add_view(image, k, v.pose);
    }
    m.finish();
    return m;
  }();
  return model;
}

TEST(SurfaceModel, PointsLieOnTheMeshWithOutwardNormals) {
  const SurfaceModel& m = surface();
  ASSERT_TRUE(m.ready());
  ASSERT_GT(m.points().size(), 1000U);
  std::size_t off = 0;
  std::size_t inward = 0;
  for (const SurfacePoint& p : m.points()) {
    // The union of two spheres: the distance to its surface from outside or on it.
    const float da = glm::length(p.position - kCentreA) - kRadiusA;
    const float db = glm::length(p.position - kCentreB) - kRadiusB;
    const float d = std::min(da, db);
    off += std::fabs(d) > 0.002f ? 1U : 0U;  // 5 % of the radius: the light field's depth
    const glm::vec3 c = da < db ? kCentreA : kCentreB;
    inward += glm::dot(p.normal, glm::normalize(p.position - c)) < 0.7f ? 1U : 0U;
  }
  EXPECT_LT(off, m.points().size() / 50) << off << " of " << m.points().size();
  EXPECT_LT(inward, m.points().size() / 20) << inward << " of " << m.points().size();
}

TEST(SurfaceModel, NearestIsWithinACellOfTheTrueNearest) {
  const SurfaceModel& m = surface();
  const float radius = m.radius();
  const glm::vec3 centre = lfr::testing::shared_recognition_fixture().database.objects()[0].centre;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.2f * radius, 1.2f * radius);
  const float cell = 2.5f * radius / 64.0f;
  for (int i = 0; i < 300; ++i) {
    const glm::vec3 x = centre + glm::vec3(u(rng), u(rng), u(rng));
    const SurfacePoint* got = m.nearest(x);
    ASSERT_NE(got, nullptr);
    float best = INFINITY;
    for (const SurfacePoint& p : m.points()) {
      best = std::min(best, glm::length(p.position - x));
    }
    // Exact at a cell's centre; a query elsewhere in the cell is off by at most its diagonal.
    EXPECT_LE(glm::length(got->position - x), best + 1.8f * cell);
  }
  EXPECT_EQ(m.nearest(centre + glm::vec3(2.0f * radius)), nullptr);
}

struct Observed {
  lfr::testing::RecognitionFixture::Frame frame;
  std::vector<glm::vec3> points = std::vector<glm::vec3>(400);
  std::size_t count = 0;
};

Observed observe(const lfr::lf::Pose& truth) {
  auto& fx = lfr::testing::shared_recognition_fixture();
  Observed o{fx.frame(truth)};
  lfr::recog::RecogniserFrame f;
  f.k = fx.k;
  f.rgb = o.frame.image.rgb;
  f.depth = o.frame.image.depth;
  o.count = lfr::recog::detail::observed_points(f, o.frame.image.mask, o.frame.roi, o.points);
  return o;
}

TEST(ObservedPoints, SampleTheForegroundEvenlyWithinCapacity) {
  auto& fx = lfr::testing::shared_recognition_fixture();
  const lfr::lf::Pose truth = fx.pose_at(rotation_of(30.0f, {1, 0, 0}), 160.0f, 120.0f, 0.3f);
  const Observed o = observe(truth);
  ASSERT_GT(o.count, 200U);
  ASSERT_LE(o.count, o.points.size());
  for (std::size_t i = 0; i < o.count; ++i) {
    // Each is a foreground pixel's centre at its depth.
    const glm::vec3& p = o.points[i];
    const float u = fx.k.fx * p.x / p.z + fx.k.cx - 0.5f;
    const float v = fx.k.fy * p.y / p.z + fx.k.cy - 0.5f;
    const auto x = static_cast<std::uint32_t>(std::lround(u));
    const auto y = static_cast<std::uint32_t>(std::lround(v));
    ASSERT_NEAR(u, float(x), 1e-3f);
    ASSERT_NEAR(v, float(y), 1e-3f);
    EXPECT_NE(o.frame.image.mask[y * fx.k.width + x], 0);
    EXPECT_FLOAT_EQ(o.frame.image.depth[y * fx.k.width + x], p.z);
  }
  // No depth: no points.
  lfr::recog::RecogniserFrame f;
  f.k = fx.k;
  f.rgb = o.frame.image.rgb;
  std::vector<glm::vec3> out(10);
  EXPECT_EQ(lfr::recog::detail::observed_points(f, {}, o.frame.roi, out), 0U);
}

TEST(DepthAlignment, RecoversKnownPosesFromStartsFarOff) {
  auto& fx = lfr::testing::shared_recognition_fixture();
  const glm::vec3 centre = fx.database.objects()[0].centre;
  const float starts[][5] = {// truth rotation (deg, axis), start offset (deg about a fixed axis)
                             {40, 1, 2, 0.5f, 20},
                             {150, 0, 1, 1, 25},
                             {260, 1, 1, 0, 15},
                             {75, 0.3f, 0.2f, 1, 30}};
  for (const auto& s : starts) {
    const lfr::lf::Pose truth =
        fx.pose_at(rotation_of(s[0], {s[1], s[2], s[3]}), 150.0f, 110.0f, 0.35f);
    const Observed o = observe(truth);
    ASSERT_GT(o.count, 100U);
    const glm::vec3 c = truth.rotation * centre + truth.translation;
    lfr::lf::Pose start =
        lfr::recog::rotate_about(truth, glm::normalize(glm::vec3(1, -1, 2)), glm::radians(s[4]), c);
    start.translation += glm::vec3(0.006f, -0.004f, 0.015f);
    lfr::recog::detail::AlignOptions options;
    options.iterations = 16;  // from 30 degrees off; the recogniser's starts are nearer
    const auto a = lfr::recog::detail::align_to_surface(
        surface(), std::span(o.points).first(o.count), start, options);
    // The shape turns freely about the line through its spheres' centres (only the texture
    // tells those turns apart): that line and the centre must be where the truth has them.
    const glm::vec3 axis = glm::normalize(kCentreB - kCentreA);
    const float cos_axis = glm::dot(a.pose.rotation * axis, truth.rotation * axis);
    EXPECT_GT(cos_axis, std::cos(glm::radians(1.0f))) << s[0];
    EXPECT_LT(glm::distance(a.pose.rotation * kCentreA + a.pose.translation,
                            truth.rotation * kCentreA + truth.translation),
              0.001f)
        << s[0];
    EXPECT_GT(a.inlier_share, 0.9f);
    EXPECT_GT(a.iterations, 0U);
  }
}

TEST(DepthAlignment, LeavesThePoseAloneWithoutPointsOrSteps) {
  auto& fx = lfr::testing::shared_recognition_fixture();
  const lfr::lf::Pose truth = fx.pose_at(rotation_of(40.0f, {0, 1, 0}), 160.0f, 120.0f, 0.35f);
  const Observed o = observe(truth);
  lfr::lf::Pose start = truth;
  start.translation.z += 0.01f;
  lfr::recog::detail::AlignOptions none;
  none.iterations = 0;
  const auto a = lfr::recog::detail::align_to_surface(surface(), std::span(o.points).first(o.count),
                                                      start, none);
  EXPECT_EQ(a.pose.translation, start.translation);
  const auto b =
      lfr::recog::detail::align_to_surface(surface(), std::span(o.points).first(5), start, {});
  EXPECT_EQ(b.pose.translation, start.translation);
  EXPECT_EQ(b.iterations, 0U);
  const auto c = lfr::recog::detail::align_to_surface(SurfaceModel{}, o.points, start, {});
  EXPECT_EQ(c.iterations, 0U);
}

}  // namespace

namespace {

TEST(DepthAlignment, LeavesTheTurnAboutASymmetricAxisAlone) {
  // The shape is the same turned about its axis: a start turned so fits as well as the truth,
  // and the alignment must not spin it further with the pairing's noise.
  auto& fx = lfr::testing::shared_recognition_fixture();
  const lfr::lf::Pose truth = fx.pose_at(rotation_of(50.0f, {0, 1, 0.3f}), 160.0f, 120.0f, 0.35f);
  const Observed o = observe(truth);
  const glm::vec3 axis = truth.rotation * glm::normalize(kCentreB - kCentreA);
  const glm::vec3 pivot = truth.rotation * kCentreA + truth.translation;
  const lfr::lf::Pose start = lfr::recog::rotate_about(truth, axis, glm::radians(30.0f), pivot);
  const auto a = lfr::recog::detail::align_to_surface(surface(), std::span(o.points).first(o.count),
                                                      start, {});
  EXPECT_LT(lfr::testing::rotation_error_deg(a.pose.rotation, start.rotation), 1.0);
  EXPECT_LT(glm::distance(a.pose.translation, start.translation), 0.001f);
}

TEST(SixDof, SolvesWhatIsDeterminedAndLeavesTheRest) {
  using lfr::recog::detail::Matrix6;
  using lfr::recog::detail::Vector6;
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  // A full-rank system: the same answer as LDL^T.
  Matrix6 a{};
  Vector6 b{};
  for (int n = 0; n < 20; ++n) {
    Vector6 j{};
    for (double& x : j) {
      x = g(rng);
    }
    for (std::size_t r = 0; r < 6; ++r) {
      for (std::size_t c = 0; c < 6; ++c) {
        a[r][c] += j[r] * j[c];
      }
      b[r] += j[r];
    }
  }
  Vector6 x{};
  Vector6 y{};
  ASSERT_TRUE(lfr::recog::detail::solve_determined(a, b, 1e-6, x));
  ASSERT_TRUE(lfr::recog::detail::solve_ldlt(a, b, y));
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(x[i], y[i], 1e-9 * (1.0 + std::fabs(y[i])));
  }
  // Rank one (every row along u): only u's component moves.
  const Vector6 u{1.0, 2.0, 0.0, -1.0, 0.5, 0.0};
  Matrix6 r1{};
  for (std::size_t r = 0; r < 6; ++r) {
    for (std::size_t c = 0; c < 6; ++c) {
      r1[r][c] = u[r] * u[c];
    }
  }
  const Vector6 rhs{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  ASSERT_TRUE(lfr::recog::detail::solve_determined(r1, rhs, 1e-3, x));
  double uu = 0.0;
  double ub = 0.0;
  for (std::size_t i = 0; i < 6; ++i) {
    uu += u[i] * u[i];
    ub += u[i] * rhs[i];
  }
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(x[i], u[i] * ub / (uu * uu), 1e-9);  // the minimum-norm solution
  }
  EXPECT_FALSE(lfr::recog::detail::solve_determined(Matrix6{}, rhs, 1e-3, x));
}

}  // namespace

namespace {

using lfr::recog::detail::ContourField;

// The silhouette's boundary field: every pixel's nearest boundary pixel, against brute force.
TEST(ContourField, NearestBoundaryPixelAgainstBruteForce) {
  auto& fx = lfr::testing::shared_recognition_fixture();
  const lfr::lf::Pose truth = fx.pose_at(rotation_of(35.0f, {1, 0, 1}), 150.0f, 120.0f, 0.35f);
  const auto frame = fx.frame(truth);
  const auto& mask = frame.image.mask;
  const std::uint32_t w = fx.k.width;
  const std::uint32_t h = fx.k.height;
  ContourField field(std::size_t{w} * h);
  const lfr::recog::Roi window{frame.roi.x - 10, frame.roi.y - 10, frame.roi.width + 20,
                               frame.roi.height + 20};
  ASSERT_TRUE(field.build(mask, w, h, window));
  std::vector<glm::vec2> boundary;
  for (int y = window.y; y < window.y + window.height; ++y) {
    for (int x = window.x; x < window.x + window.width; ++x) {
      const auto at = [&](int xx, int yy) {
        return xx >= window.x && yy >= window.y && xx < window.x + window.width &&
               yy < window.y + window.height && mask[std::size_t(yy) * w + std::size_t(xx)] != 0;
      };
      if (at(x, y) && (!at(x - 1, y) || !at(x + 1, y) || !at(x, y - 1) || !at(x, y + 1))) {
        boundary.emplace_back(float(x) + 0.5f, float(y) + 0.5f);
      }
    }
  }
  ASSERT_GT(boundary.size(), 50U);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> ux(float(window.x), float(window.x + window.width));
  std::uniform_real_distribution<float> uy(float(window.y), float(window.y + window.height));
  for (int i = 0; i < 300; ++i) {
    const glm::vec2 q(ux(rng), uy(rng));
    glm::vec2 got;
    ASSERT_TRUE(field.nearest(q.x, q.y, got));
    float best = INFINITY;
    for (const auto& b : boundary) {
      best = std::min(best, glm::distance(b, glm::floor(q) + 0.5f));
    }
    // Two 8-connected sweeps: exact or within a pixel or two of it.
    EXPECT_LE(glm::distance(got, glm::floor(q) + 0.5f), best + 1.5f);
  }
  glm::vec2 out;
  EXPECT_FALSE(field.nearest(float(window.x) - 2.0f, float(window.y), out));
  // A window without a boundary.
  std::vector<std::uint8_t> empty(mask.size(), 0);
  EXPECT_FALSE(field.build(empty, w, h, window));
}

// The outline's alignment pulls a start that is too near or too far, and turned, back onto
// the silhouette: the distance is what it pins best.
TEST(ContourAlignment, RecoversDistanceAndPlacementFromTheOutline) {
  auto& fx = lfr::testing::shared_recognition_fixture();
  const glm::vec3 centre = fx.database.objects()[0].centre;
  for (const float scale : {0.85f, 1.15f}) {
    const lfr::lf::Pose truth = fx.pose_at(rotation_of(60.0f, {0, 1, 0.4f}), 170.0f, 115.0f, 0.4f);
    const auto frame = fx.frame(truth);
    ContourField field(std::size_t{fx.k.width} * fx.k.height);
    const lfr::recog::Roi window{frame.roi.x - 15, frame.roi.y - 15, frame.roi.width + 30,
                                 frame.roi.height + 30};
    ASSERT_TRUE(field.build(frame.image.mask, fx.k.width, fx.k.height, window));
    const glm::vec3 c = truth.rotation * centre + truth.translation;
    lfr::lf::Pose start =
        lfr::recog::rotate_about(truth, glm::normalize(glm::vec3(1, 1, 0)), glm::radians(6.0f), c);
    start.translation += (scale - 1.0f) * c + glm::vec3(0.004f, -0.003f, 0.0f);
    lfr::recog::detail::ContourScratch scratch(300);
    const lfr::lf::Pose got = lfr::recog::detail::align_to_contour(
        surface(), field, fx.k, start, float(std::max(frame.roi.width, frame.roi.height)), scratch,
        6);
    const float before = glm::distance(start.translation, truth.translation);
    const float after = glm::distance(got.translation, truth.translation);
    EXPECT_LT(after, 0.25f * before) << scale;
    EXPECT_LT(after, 0.012f) << scale;  // 3 % of the distance
  }
}

}  // namespace
