// The analysis-by-synthesis objective on images worked out by hand, and robust_score()'s
// invariances (lighting, clutter, occlusion) on views of a light field.
#include "lfr/lf/render/view_comparison.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <tuple>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "lfr/lf/render/cpu_renderer.hpp"
#include "mesh_support.hpp"

namespace {

using lfr::lf::compare_view;
using lfr::lf::Dissimilarity;
using lfr::lf::Error;
using lfr::lf::Intrinsics;

constexpr Intrinsics kTwoByTwo{1.0f, 1.0f, 1.0f, 1.0f, 2, 2};

struct Rendered {
  // Pixel 0: white at 1 m; pixel 1: black at 2 m; pixels 2 and 3: not covered.
  std::vector<std::uint8_t> rgb{255, 255, 255, 0, 0, 0, 9, 9, 9, 9, 9, 9};
  std::vector<float> depth{1.0f, 2.0f, 7.0f, 7.0f};  // uncovered pixels' values never count
  std::vector<std::uint8_t> mask{255, 255, 0, 0};
  lfr::lf::ViewBuffers buffers() { return {rgb, depth, mask}; }
};

const std::vector<std::uint8_t> kWhite(12, 255);
const std::vector<float> kObservedDepth{1.1f, 0.0f, 1.0f, 0.0f};
const std::vector<std::uint8_t> kObservedMask{1, 0, 1, 0};

TEST(ViewComparison, ComparesWhereTheCandidateCoversTheObject) {
  Rendered r;
  const Dissimilarity d =
      compare_view(kTwoByTwo, r.buffers(), {kWhite, kObservedDepth, {}}).value();
  EXPECT_EQ(d.pixels, 2u);
  EXPECT_NEAR(d.intensity_ssd, 1.0, 1e-9);  // white on white, black on white
  EXPECT_EQ(d.depth_pixels, 1u);
  EXPECT_NEAR(d.depth_ssd, 0.01, 1e-7);  // 1.0 against 1.1
  EXPECT_EQ(d.depth_missing, 1u);        // 2 m rendered where the camera saw nothing
}

TEST(ViewComparison, AnObservedMaskMakesTheCandidatePayForWhatItMisses) {
  Rendered r;
  const Dissimilarity d =
      compare_view(kTwoByTwo, r.buffers(), {kWhite, kObservedDepth, kObservedMask}).value();
  EXPECT_EQ(d.pixels, 3u);                  // pixel 2: object observed, not rendered
  EXPECT_NEAR(d.intensity_ssd, 2.0, 1e-9);  // ... background (0) against white (1)
  EXPECT_EQ(d.depth_missing, 2u);
  // (2 + 1e4 * (0.01 + 2 * 0.05^2)) / 3
  EXPECT_NEAR(d.score(), (2.0 + 1e4 * 0.015) / 3.0, 1e-4);
}

TEST(ViewComparison, WithoutObservedDepthOnlyIntensityCounts) {
  Rendered r;
  const Dissimilarity d = compare_view(kTwoByTwo, r.buffers(), {kWhite, {}, {}}).value();
  EXPECT_EQ(d.depth_pixels + d.depth_missing, 0u);
  EXPECT_NEAR(d.score(), 0.5, 1e-9);
}

TEST(ViewComparison, NothingToCompareIsInfinitelyFarAndSumsAdd) {
  Rendered r;
  r.mask.assign(4, 0);
  const Dissimilarity empty = compare_view(kTwoByTwo, r.buffers(), {kWhite, {}, {}}).value();
  EXPECT_EQ(empty.pixels, 0u);
  EXPECT_TRUE(std::isinf(empty.score()));
  Dissimilarity a{1.0, 0.5, 2, 1, 1};
  a += Dissimilarity{2.0, 0.25, 3, 2, 0};
  EXPECT_EQ(a.pixels, 5u);
  EXPECT_DOUBLE_EQ(a.intensity_ssd, 3.0);
  EXPECT_DOUBLE_EQ(a.depth_ssd, 0.75);
  EXPECT_EQ(a.depth_pixels, 3u);
  EXPECT_EQ(a.depth_missing, 1u);
}

TEST(ViewComparison, RefusesBuffersOfTheWrongSize) {
  Rendered r;
  const std::vector<std::uint8_t> short_rgb(11, 0);
  EXPECT_EQ(compare_view(kTwoByTwo, r.buffers(), {short_rgb, {}, {}}).error(),
            Error::invalid_argument);
  const std::vector<float> one_depth{0.0f};
  EXPECT_EQ(compare_view(kTwoByTwo, r.buffers(), {kWhite, one_depth, {}}).error(),
            Error::invalid_argument);
  const std::vector<std::uint8_t> one_mask{1};
  EXPECT_EQ(compare_view(kTwoByTwo, r.buffers(), {kWhite, {}, one_mask}).error(),
            Error::invalid_argument);
  EXPECT_EQ(compare_view(kTwoByTwo, {r.rgb, r.depth, {}}, {kWhite, {}, {}}).error(),
            Error::invalid_argument);  // the rendered mask is required
  EXPECT_EQ(compare_view(kTwoByTwo, {r.rgb, {}, r.mask}, {kWhite, kObservedDepth, {}}).error(),
            Error::invalid_argument);  // depth to compare needs rendered depth
  EXPECT_EQ(compare_view({}, r.buffers(), {kWhite, {}, {}}).error(), Error::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// robust_score(): the sums on a 4x4 view worked out by hand.

using lfr::lf::ObservedImage;
using lfr::lf::SimilarityWeights;

constexpr Intrinsics kFourByFour{1.0f, 1.0f, 2.0f, 2.0f, 4, 4};
constexpr double kTau = 0.02;  // ObservedImage's default truncation
// Luma over the covered pixels 0..5: rendered 0, 0.2, ..., 1; observed 0.2, 0, 0.4, 0.4, 1,
// 0.8. n = 6: var_r = 2.2/6 - 0.5^2 = 7/60, var_o = 2/6 - (2.8/6)^2 = 26/225,
// cov = 2/6 - 0.5 * 2.8/6 = 1/10.
const double kNcc = 0.1 / std::sqrt(7.0 / 60.0 * 26.0 / 225.0);
// With the observed mask, only the covered pixels it marks (2..5) are correlated: rendered
// 0.4 .. 1, observed 0.4, 0.4, 1, 0.8. n = 4: var_r = 2.16/4 - 0.7^2 = 0.05,
// var_o = 1.96/4 - 0.65^2 = 0.0675, cov = 2/4 - 0.7 * 0.65 = 0.045.
const double kMaskedNcc = 0.045 / std::sqrt(0.05 * 0.0675);

std::vector<std::uint8_t> grey(const std::vector<int>& levels) {
  std::vector<std::uint8_t> rgb;
  for (const int v : levels) {
    rgb.insert(rgb.end(), 3, static_cast<std::uint8_t>(v));
  }
  return rgb;
}

// Rendered: pixels 0..5 covered at 1 m. Observed mask: pixels 2..7, so 0 and 1 are rendered
// only, 6 and 7 observed only. Observed depth on 0..5: 1 cm off, an occluder 5 cm nearer,
// none, exact, 3 cm off, 1 cm off; on 6 a depth (missing in the rendering). Pixels 8..15:
// clutter, outside both masks.
struct HandMade {
  std::vector<std::uint8_t> rendered_rgb =
      grey({0, 51, 102, 153, 204, 255, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
  std::vector<float> rendered_depth{1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  std::vector<std::uint8_t> rendered_mask{255, 255, 255, 255, 255, 255, 0, 0,
                                          0,   0,   0,   0,   0,   0,   0, 0};
  std::vector<std::uint8_t> observed_rgb =
      grey({51, 0, 102, 102, 255, 204, 255, 255, 17, 200, 90, 30, 250, 5, 128, 77});
  std::vector<float> observed_depth{1.01f, 0.95f, 0.0f, 1.0f, 1.03f, 0.99f, 1.0f, 0.0f,
                                    0.5f,  0.4f,  0.3f, 0.6f, 0.5f,  0.5f,  0.7f, 0.2f};
  std::vector<std::uint8_t> observed_mask{0, 0, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0};

  lfr::lf::ViewBuffers rendered() { return {rendered_rgb, rendered_depth, rendered_mask}; }
  [[nodiscard]] ObservedImage observed(bool with_depth, bool with_mask) const {
    ObservedImage o{observed_rgb, {}, {}};
    if (with_depth) {
      o.depth = observed_depth;
    }
    if (with_mask) {
      o.mask = observed_mask;
    }
    return o;
  }
};

TEST(RobustScore, EverySumIsTheOneWorkedOutByHand) {
  HandMade h;
  const Dissimilarity d = compare_view(kFourByFour, h.rendered(), h.observed(true, true)).value();
  EXPECT_EQ(d.covered, 6u);
  EXPECT_EQ(d.correlated, 4u);
  EXPECT_NEAR(d.sum_r, 2.8, 1e-12);
  EXPECT_NEAR(d.sum_o, 2.6, 1e-12);
  EXPECT_NEAR(d.sum_rr, 2.16, 1e-12);
  EXPECT_NEAR(d.sum_oo, 1.96, 1e-12);
  EXPECT_NEAR(d.sum_ro, 2.0, 1e-12);
  EXPECT_EQ(d.only_rendered, 2u);
  EXPECT_EQ(d.only_observed, 2u);
  EXPECT_EQ(d.depth_pixels, 5u);
  EXPECT_EQ(d.depth_missing, 2u);  // pixel 2 (observed none), pixel 6 (rendered none)
  // 1e-4 + min(25e-4, 4e-4) + 0 + min(9e-4, 4e-4) + 1e-4
  EXPECT_NEAR(d.depth_robust, 1e-3, 1e-9);
  EXPECT_NEAR(d.depth_ssd, 3.6e-3, 1e-9);  // the plain sums are as before
  EXPECT_EQ(d.pixels, 8u);
  EXPECT_NEAR(d.intensity_ssd, 5 * 0.04 + 2.0, 1e-12);

  EXPECT_NEAR(d.ncc(), kMaskedNcc, 1e-12);
  EXPECT_NEAR(d.appearance_term(), 1.0 - kMaskedNcc, 1e-12);
  EXPECT_NEAR(d.silhouette_term(), 4.0 / 8.0, 1e-12);  // 1 - IoU: 4 disagree of 8 in the union
  // (1e-3 + 2 tau^2) / (7 tau^2)
  EXPECT_NEAR(d.depth_term(), 9.0 / 14.0, 1e-6);
  EXPECT_NEAR(d.robust_score(), 1.0 - kMaskedNcc + 0.5 + 9.0 / 14.0, 1e-6);
  EXPECT_NEAR(d.robust_score({2.0, 0.0, 0.5}), 2.0 * (1.0 - kMaskedNcc) + 0.5 * 9.0 / 14.0, 1e-6);
}

TEST(RobustScore, ATruncationBeyondEveryErrorLeavesTheSquaredErrors) {
  HandMade h;
  ObservedImage o = h.observed(true, true);
  o.depth_truncation_m = 0.1f;
  const Dissimilarity d = compare_view(kFourByFour, h.rendered(), o).value();
  EXPECT_NEAR(d.depth_robust, d.depth_ssd, 1e-12);
  EXPECT_NEAR(d.depth_term(0.1), (3.6e-3 + 2 * 0.01) / (0.01 * 7.0), 1e-6);
}

TEST(RobustScore, WithoutAMaskOrDepthTheirTermsAreZero) {
  HandMade h;
  const Dissimilarity no_mask =
      compare_view(kFourByFour, h.rendered(), h.observed(true, false)).value();
  EXPECT_EQ(no_mask.only_rendered, 0u);
  EXPECT_EQ(no_mask.only_observed, 0u);
  EXPECT_EQ(no_mask.silhouette_term(), 0.0);
  EXPECT_EQ(no_mask.covered, 6u);
  EXPECT_EQ(no_mask.correlated, 6u);  // without a mask every covered pixel is
  EXPECT_NEAR(no_mask.ncc(), kNcc, 1e-12);
  EXPECT_EQ(no_mask.depth_missing, 1u);  // pixel 6 is no longer compared
  EXPECT_NEAR(no_mask.depth_term(), (1e-3 + kTau * kTau) / (6.0 * kTau * kTau), 1e-6);

  const Dissimilarity no_depth =
      compare_view(kFourByFour, h.rendered(), h.observed(false, true)).value();
  EXPECT_EQ(no_depth.depth_robust, 0.0);
  EXPECT_EQ(no_depth.depth_term(), 0.0);
  EXPECT_NEAR(no_depth.robust_score(), 1.0 - kMaskedNcc + 0.5, 1e-12);

  const Dissimilarity neither =
      compare_view(kFourByFour, h.rendered(), h.observed(false, false)).value();
  EXPECT_NEAR(neither.robust_score(), 1.0 - kNcc, 1e-12);
}

TEST(RobustScore, PartialSumsAddUpToTheWhole) {
  // The first row and the other three as views of their own, as the GPU's rows are summed.
  HandMade h;
  const ObservedImage all = h.observed(true, true);
  const Dissimilarity whole = compare_view(kFourByFour, h.rendered(), all).value();
  const auto part = [&](std::size_t first_row, std::uint32_t rows) {
    const std::size_t p0 = first_row * 4;
    const std::size_t n = std::size_t{rows} * 4;
    const Intrinsics k{1.0f, 1.0f, 2.0f, 2.0f, 4, rows};
    const lfr::lf::ViewBuffers r{std::span(h.rendered_rgb).subspan(3 * p0, 3 * n),
                                 std::span(h.rendered_depth).subspan(p0, n),
                                 std::span(h.rendered_mask).subspan(p0, n)};
    const ObservedImage o{all.rgb.subspan(3 * p0, 3 * n), all.depth.subspan(p0, n),
                          all.mask.subspan(p0, n)};
    return compare_view(k, r, o).value();
  };
  Dissimilarity sum = part(0, 1);
  sum += part(1, 3);
  EXPECT_EQ(sum.pixels, whole.pixels);
  EXPECT_EQ(sum.covered, whole.covered);
  EXPECT_EQ(sum.correlated, whole.correlated);
  EXPECT_EQ(sum.only_rendered, whole.only_rendered);
  EXPECT_EQ(sum.only_observed, whole.only_observed);
  EXPECT_EQ(sum.depth_pixels, whole.depth_pixels);
  EXPECT_EQ(sum.depth_missing, whole.depth_missing);
  for (const auto m :
       {&Dissimilarity::intensity_ssd, &Dissimilarity::depth_ssd, &Dissimilarity::sum_r,
        &Dissimilarity::sum_o, &Dissimilarity::sum_rr, &Dissimilarity::sum_oo,
        &Dissimilarity::sum_ro, &Dissimilarity::depth_robust}) {
    EXPECT_NEAR(sum.*m, whole.*m, 1e-12);
  }
  EXPECT_NEAR(sum.robust_score(), whole.robust_score(), 1e-12);
}

TEST(RobustScore, AFlatOrTinyViewHasNoCorrelationAndNothingCoveredIsInfinitelyFar) {
  HandMade h;
  const ObservedImage o = h.observed(true, true);
  std::fill(h.rendered_rgb.begin(), h.rendered_rgb.begin() + 18, 128);  // flat where covered
  const Dissimilarity flat = compare_view(kFourByFour, h.rendered(), o).value();
  EXPECT_EQ(flat.ncc(), 0.0);
  EXPECT_EQ(flat.appearance_term(), 1.0);
  h.rendered_mask.assign(16, 0);
  h.rendered_mask[3] = 255;
  const Dissimilarity one = compare_view(kFourByFour, h.rendered(), o).value();
  EXPECT_EQ(one.covered, 1u);
  EXPECT_EQ(one.ncc(), 0.0);
  h.rendered_mask[3] = 0;
  const Dissimilarity none = compare_view(kFourByFour, h.rendered(), o).value();
  EXPECT_GT(none.pixels, 0u);                    // the observed object is still compared ...
  EXPECT_TRUE(std::isinf(none.robust_score()));  // ... but a candidate that shows nothing loses
  EXPECT_TRUE(std::isinf(Dissimilarity{}.robust_score()));
}

// Where the candidate strays off the observed object, only the silhouette pays: what the
// frame shows there (background, clutter) leaves the appearance alone, so that a candidate a
// little too large costs about what one a little too small does.
TEST(RobustScore, TheAppearanceIgnoresWhatACandidateCoversOffTheObject) {
  HandMade h;
  const Dissimilarity before =
      compare_view(kFourByFour, h.rendered(), h.observed(false, true)).value();
  h.observed_rgb[0] = h.observed_rgb[1] = h.observed_rgb[2] = 250;  // pixel 0: rendered only
  h.observed_rgb[3] = h.observed_rgb[4] = h.observed_rgb[5] = 7;    // pixel 1: rendered only
  const Dissimilarity after =
      compare_view(kFourByFour, h.rendered(), h.observed(false, true)).value();
  EXPECT_EQ(after.ncc(), before.ncc());
  EXPECT_EQ(after.silhouette_term(), before.silhouette_term());
  EXPECT_NE(after.intensity_ssd, before.intensity_ssd);             // the plain SSD still sees them
  h.observed_rgb[6] = h.observed_rgb[7] = h.observed_rgb[8] = 250;  // pixel 2: on the object
  const Dissimilarity on = compare_view(kFourByFour, h.rendered(), h.observed(false, true)).value();
  EXPECT_NE(on.ncc(), before.ncc());
}

TEST(RobustScore, RefusesATruncationThatIsNotPositiveWhereThereIsDepth) {
  HandMade h;
  for (const float tau : {0.0f, -0.02f, std::numeric_limits<float>::quiet_NaN()}) {
    ObservedImage o = h.observed(true, false);
    o.depth_truncation_m = tau;
    EXPECT_EQ(compare_view(kFourByFour, h.rendered(), o).error(), Error::invalid_argument) << tau;
    o.depth = {};
    EXPECT_TRUE(compare_view(kFourByFour, h.rendered(), o)) << "unused without depth";
  }
}

// ---------------------------------------------------------------------------------------------
// robust_score() on views of a light field: lighting, clutter and occlusion.

using lfr::lf::CpuRenderer;
using lfr::lf::Pose;
using lfr::lf::RenderMode;
using lfr::testing::Image;

// Two striped spheres (texture for the appearance term, an asymmetric shape for silhouette
// and depth), colours in 0.25..0.55 so that a gain up to 1.5 and an offset of +-0.1 keep
// them clear of 0 and 1.
lfr::lf::Mesh muted_striped_spheres() {
  auto mesh = lfr::testing::sphere_mesh({0.0f, 0.0f, 0.0f}, 0.08f, 4);
  lfr::testing::append_mesh(mesh, lfr::testing::sphere_mesh({0.05f, -0.03f, 0.07f}, 0.04f, 3));
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3 p = mesh.positions[i];
    const float s = 0.5f + 0.5f * std::sin(120.0f * p.x + 40.0f * p.y);
    const float t = 0.5f + 0.5f * std::cos(60.0f * p.z);
    mesh.colours[i] = glm::vec3(0.25f) + 0.3f * glm::vec3(s, t, 1.0f - s);
  }
  return mesh;
}

const lfr::testing::MeshLightField& fixture() {
  static const lfr::testing::MeshLightField f(muted_striped_spheres(), 2, 64);
  return f;
}

constexpr Intrinsics kView{100.0f, 100.0f, 32.0f, 32.0f, 64, 64};

Pose true_pose() {
  const glm::vec3 c = fixture().file.info().centre;
  return Pose::look_at(c + 0.45f * glm::normalize(glm::vec3(0.3f, -0.2f, -1.0f)), c, {0, 1, 0});
}

Image render(const Pose& pose) {
  const auto cpu = CpuRenderer::create(fixture().file).value();
  Image img(kView.pixels());
  EXPECT_TRUE(cpu.render(kView, pose, RenderMode::fast, img.buffers()));
  return img;
}

// The object turned by `degrees` about model axis `axis` through its centre.
Pose turned(const Pose& p, const glm::vec3& axis, float degrees) {
  const glm::vec3 c = fixture().file.info().centre;
  const glm::mat3 turn = Pose::from_axis_angle(glm::radians(degrees) * axis, {}).rotation;
  Pose q = p;
  q.rotation = p.rotation * turn;
  q.translation = p.translation + p.rotation * c - q.rotation * c;
  return q;
}

// The truth first, then each rotation axis +-3 degrees and each camera axis +-1 cm.
std::vector<Pose> candidates_around(const Pose& truth) {
  constexpr float kDegrees = 3.0f;
  constexpr float kMetres = 0.01f;
  std::vector<Pose> out{truth};
  for (const glm::vec3 axis : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)}) {
    for (const float sign : {-1.0f, 1.0f}) {
      out.push_back(turned(truth, axis, sign * kDegrees));
      Pose moved = truth;
      moved.translation += sign * kMetres * axis;
      out.push_back(moved);
    }
  }
  return out;
}

ObservedImage observed_of(const Image& img, bool with_depth, bool with_mask) {
  ObservedImage o{img.rgb, {}, {}};
  if (with_depth) {
    o.depth = img.depth;
  }
  if (with_mask) {
    o.mask = img.mask;
  }
  return o;
}

class RobustScoreLighting : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(RobustScoreLighting, AGainAndAnOffsetLeaveTheScoreAlone) {
  const auto [gain, offset] = GetParam();
  const Pose truth = true_pose();
  Image rendered = render(truth);
  Image lit = rendered;
  for (std::uint8_t& c : lit.rgb) {
    c = static_cast<std::uint8_t>(std::clamp(std::lround(gain * c + offset * 255.0), 0L, 255L));
  }
  const Dissimilarity clean =
      compare_view(kView, rendered.buffers(), observed_of(rendered, true, true)).value();
  const Dissimilarity d =
      compare_view(kView, rendered.buffers(), observed_of(lit, true, true)).value();
  ASSERT_GT(d.covered, 1000u);
  // (Plain SSD moves by up to 0.08 here, the appearance term by 5e-4.)
  EXPECT_LT(d.appearance_term(), 1e-3) << "8-bit rounding is all that differs";
  EXPECT_EQ(d.silhouette_term(), clean.silhouette_term());
  EXPECT_EQ(d.depth_term(), clean.depth_term());
  EXPECT_NEAR(d.robust_score(), clean.robust_score(), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(GainOffset, RobustScoreLighting,
                         ::testing::Combine(::testing::Values(0.5, 1.0, 1.5),
                                            ::testing::Values(-0.1, 0.0, 0.1)));

void expect_same_sums(const Dissimilarity& a, const Dissimilarity& b) {
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_EQ(a.covered, b.covered);
  EXPECT_EQ(a.correlated, b.correlated);
  EXPECT_EQ(a.only_rendered, b.only_rendered);
  EXPECT_EQ(a.only_observed, b.only_observed);
  EXPECT_EQ(a.depth_pixels, b.depth_pixels);
  EXPECT_EQ(a.depth_missing, b.depth_missing);
  for (const auto m :
       {&Dissimilarity::intensity_ssd, &Dissimilarity::depth_ssd, &Dissimilarity::sum_r,
        &Dissimilarity::sum_o, &Dissimilarity::sum_rr, &Dissimilarity::sum_oo,
        &Dissimilarity::sum_ro, &Dissimilarity::depth_robust}) {
    EXPECT_EQ(a.*m, b.*m);
  }
}

TEST(RobustScore, ClutterOutsideBothMasksChangesNothing) {
  const Pose truth = true_pose();
  const Image observed = render(truth);
  // A candidate off the truth, so that its coverage and the observed mask differ.
  Image candidate = render(turned(truth, {0, 1, 0}, 6.0f));
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> colour(0, 255);
  std::uniform_real_distribution<float> depth(0.2f, 1.0f);
  for (const bool with_mask : {false, true}) {
    Image cluttered = observed;
    std::size_t clutter = 0;
    for (std::size_t i = 0; i < kView.pixels(); ++i) {
      if (candidate.mask[i] != 0 || (with_mask && observed.mask[i] != 0)) {
        continue;
      }
      for (std::size_t c = 0; c < 3; ++c) {
        cluttered.rgb[3 * i + c] = static_cast<std::uint8_t>(colour(rng));
      }
      cluttered.depth[i] = depth(rng);
      ++clutter;
    }
    SCOPED_TRACE(with_mask ? "with a mask" : "without a mask");
    EXPECT_GT(clutter, kView.pixels() / 2);
    expect_same_sums(
        compare_view(kView, candidate.buffers(), observed_of(observed, true, with_mask)).value(),
        compare_view(kView, candidate.buffers(), observed_of(cluttered, true, with_mask)).value());
  }
}

// Hides the object's leftmost columns until `fraction` of its pixels are behind a flat plate
// of its own colour, at least 5 cm in front of every object pixel it hides; the observed mask
// loses them (a segmentation sees the plate, not the object). Returns the pixels hidden.
std::size_t occlude(Image& img, double fraction) {
  constexpr float kInFront = 0.05f;
  const std::uint32_t w = kView.width;
  std::vector<std::size_t> per_column(w, 0);
  std::size_t covered = 0;
  for (std::size_t i = 0; i < kView.pixels(); ++i) {
    if (img.mask[i] != 0) {
      ++per_column[i % w];
      ++covered;
    }
  }
  std::uint32_t end = 0;
  std::size_t hidden = 0;
  while (end < w && static_cast<double>(hidden) < fraction * static_cast<double>(covered)) {
    hidden += per_column[end++];
  }
  float plate = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < kView.pixels(); ++i) {
    if (img.mask[i] != 0 && i % w < end) {
      plate = std::min(plate, img.depth[i] - kInFront);
    }
  }
  for (std::size_t i = 0; i < kView.pixels(); ++i) {
    if (i % w < end) {
      img.rgb[3 * i] = 200;
      img.rgb[3 * i + 1] = 40;
      img.rgb[3 * i + 2] = 60;
      img.depth[i] = plate;
      img.mask[i] = 0;
    }
  }
  return hidden;
}

TEST(RobustScore, AnOccluderOverAThirdOfTheObjectStillLeavesTheTruePoseBest) {
  const Pose truth = true_pose();
  const Image clean = render(truth);
  Image occluded = clean;
  const std::size_t hidden = occlude(occluded, 0.3);
  const auto candidates = candidates_around(truth);
  const auto cpu = CpuRenderer::create(fixture().file).value();
  Image scratch(kView.pixels());
  std::vector<Dissimilarity> out(candidates.size());
  std::vector<Dissimilarity> unoccluded(1);
  for (const bool with_depth : {false, true}) {
    for (const bool with_mask : {false, true}) {
      SCOPED_TRACE(testing::Message() << "depth " << with_depth << " mask " << with_mask);
      ASSERT_TRUE(cpu.render_and_compare(kView, candidates, RenderMode::fast,
                                         observed_of(occluded, with_depth, with_mask),
                                         scratch.buffers(), out));
      for (std::size_t i = 1; i < candidates.size(); ++i) {
        EXPECT_LT(out[0].robust_score(), out[i].robust_score()) << "candidate " << i;
      }
      if (with_depth) {
        // Plain SSD does not survive it: a candidate moved 1 cm towards the plate pays less
        // for the hidden pixels' 5 cm than the truth does.
        const auto plain_best =
            std::min_element(out.begin(), out.end(),
                             [](const auto& a, const auto& b) { return a.score() < b.score(); });
        EXPECT_NE(plain_best, out.begin());
      }
      // The cost of the occluder at the true pose is bounded by how much it hides: at most
      // the hidden fraction f on silhouette and on depth (tau^2 per hidden pixel, whatever
      // its depth), and, as the plate is flat, about as much on appearance.
      ASSERT_TRUE(cpu.render_and_compare(kView, std::span(&truth, 1), RenderMode::fast,
                                         observed_of(clean, with_depth, with_mask),
                                         scratch.buffers(), unoccluded));
      const Dissimilarity& before = unoccluded[0];
      const Dissimilarity& after = out[0];
      const double f = static_cast<double>(hidden) / static_cast<double>(after.covered);
      EXPECT_NEAR(f, 0.3, 0.05);
      EXPECT_LE(after.silhouette_term() - before.silhouette_term(), f + 1e-12);
      EXPECT_LE(after.depth_term() - before.depth_term(), f + 1e-12);
      EXPECT_LE(after.appearance_term() - before.appearance_term(), 2.0 * f);
      EXPECT_LE(after.robust_score() - before.robust_score(), 4.0 * f);
    }
  }
}

}  // namespace
