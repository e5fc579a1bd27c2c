// The recogniser and its refinement by synthesis on frames rendered from a mesh (never from
// its light field): known poses recovered, anytime stops under a simulated clock, frames
// refused that cannot be right.
#include <gtest/gtest.h>

#include "lfr/platform/simulated_clock.hpp"
#include "lfr/platform/steady_clock.hpp"
#include "recognition_fixture.hpp"

namespace {

using lfr::testing::rotation_error_deg;
using lfr::testing::rotation_of;

lfr::testing::RecognitionFixture& fixture() {
  return lfr::testing::shared_recognition_fixture();
}

lfr::Deadline far_deadline(const lfr::Clock& clock) {
  return lfr::Deadline::after(clock, std::chrono::seconds(100));
}

// A synthesiser that makes every batch cost `step` on a simulated clock.
class TimedSynthesiser final : public lfr::recog::ViewSynthesiser {
 public:
  TimedSynthesiser(lfr::recog::ViewSynthesiser& inner, lfr::SimulatedClock& clock,
                   lfr::Duration step)
      : inner_(inner), clock_(clock), step_(step) {}
  const lfr::lf::LightFieldInfo& info() const noexcept override { return inner_.info(); }
  std::size_t max_batch() const noexcept override { return inner_.max_batch(); }
  lfr::expected<void, lfr::recog::Error> compare(
      const lfr::lf::Intrinsics& k, std::span<const lfr::lf::Pose> poses,
      const lfr::lf::ObservedImage& observed,
      std::span<lfr::lf::Dissimilarity> out) noexcept override {
    if (!clock_.advance(step_)) {
      return lfr::unexpected(lfr::recog::Error::invalid_input);
    }
    ++batches;
    return inner_.compare(k, poses, observed, out);
  }
  lfr::expected<void, lfr::recog::Error> render(const lfr::lf::Intrinsics& k,
                                                const lfr::lf::Pose& pose,
                                                const lfr::lf::ViewBuffers& out) noexcept override {
    return inner_.render(k, pose, out);
  }
  int batches = 0;

 private:
  lfr::recog::ViewSynthesiser& inner_;
  lfr::SimulatedClock& clock_;
  lfr::Duration step_;
};

lfr::recog::RecogniserFrame frame_of(const lfr::testing::RecognitionFixture::Frame& f,
                                     const lfr::lf::Intrinsics& k, bool depth) {
  lfr::recog::RecogniserFrame frame;
  frame.k = k;
  frame.rgb = f.image.rgb;
  if (depth) {
    frame.depth = f.image.depth;
  }
  frame.roi = f.roi;
  return frame;
}

// The refiner from `start` towards the frame rendered at the fixture, with room to converge.
lfr::recog::RefineResult refine_from(const lfr::lf::ObservedImage& observed,
                                     const lfr::lf::Pose& start) {
  auto& fx = fixture();
  lfr::SteadyClock clock;
  lfr::recog::PoseRefiner refiner;
  lfr::recog::RefineOptions options;
  options.max_iterations = 80;
  return refiner.refine(*fx.synthesiser, fx.k, observed, start, fx.object.file.info().centre,
                        options, clock, far_deadline(clock));
}

TEST(PoseRefiner, RecoversAKnownPoseFromANearbyStart) {
  auto& fx = fixture();
  const lfr::lf::Pose truth = fx.pose_at(rotation_of(40.0f, {1, 2, 0.5f}), 160.0f, 120.0f, 0.5f);
  auto frame = fx.frame(truth);
  const lfr::lf::ObservedImage observed{frame.image.rgb, frame.image.depth, frame.image.mask};
  const glm::vec3 centre = fx.object.file.info().centre;
  const glm::vec3 c = truth.rotation * centre + truth.translation;
  lfr::lf::Pose start =
      lfr::recog::rotate_about(truth, glm::normalize(glm::vec3(1, -1, 2)), glm::radians(5.0f), c);
  start.translation += glm::vec3(0.004f, -0.003f, 0.01f);
  const auto r = refine_from(observed, start);
  EXPECT_LT(r.score, r.initial_score);
  EXPECT_LT(rotation_error_deg(r.pose.rotation, truth.rotation), 1.5);
  EXPECT_LT(glm::distance(r.pose.translation, truth.translation), 0.003f);
  EXPECT_NE(r.stop, lfr::recog::RefineStop::failed);
}

// Without depth the distance rests on the object's size alone: a turned start that also stands
// 10 % too far off comes back to both. (On this fixture's full-size frames one direction at a
// time gets there too; on the sample models at the recogniser's 32-64 pixel crops it stalled
// at 4 to 6 % of the distance, which the joint move fixed: bench/RESULTS.md.)
TEST(PoseRefiner, RecoversTurnAndDistanceWithoutDepth) {
  auto& fx = fixture();
  int recovered = 0;
  const float axes[][3] = {{1, -1, 2}, {-0.5f, 1, 1}};
  for (const auto& a : axes) {
    const lfr::lf::Pose truth =
        fx.pose_at(rotation_of(70.0f, {0.2f, 1, 0.4f}), 200.0f, 90.0f, 0.5f);
    auto frame = fx.frame(truth);
    const lfr::lf::ObservedImage observed{frame.image.rgb, {}, frame.image.mask};
    const glm::vec3 centre = fx.object.file.info().centre;
    const glm::vec3 c = truth.rotation * centre + truth.translation;
    lfr::lf::Pose start = lfr::recog::rotate_about(
        truth, glm::normalize(glm::vec3(a[0], a[1], a[2])), glm::radians(6.0f), c);
    start.translation += 0.1f * c;  // 10 % too far along the line of sight
    const auto r = refine_from(observed, start);
    const glm::vec3 got = r.pose.rotation * centre + r.pose.translation;
    const double distance_error = std::abs(glm::length(got) / glm::length(c) - 1.0);
    std::printf("turned and far start: rotation error %.2f deg, distance error %.2f %%\n",
                rotation_error_deg(r.pose.rotation, truth.rotation), 100.0 * distance_error);
    EXPECT_LE(r.score, r.initial_score);
    recovered +=
        rotation_error_deg(r.pose.rotation, truth.rotation) < 2.0 && distance_error < 0.015 ? 1 : 0;
  }
  EXPECT_EQ(recovered, 2);
}

TEST(Recogniser, FindsClassAndPoseWithDepth) {
  auto& fx = fixture();
  lfr::SteadyClock clock;
  lfr::recog::ViewSynthesiser* synth[] = {fx.synthesiser.get()};
  lfr::recog::RecogniserConfig config = lfr::testing::fixture_config();
  auto recogniser = lfr::recog::Recogniser::create(config, fx.database, synth, clock);
  ASSERT_TRUE(recogniser);
  int good = 0;
  const float rotations[][4] = {{30, 1, 0, 0}, {120, 0, 1, 1}, {200, 1, 1, 0}, {75, 0.3f, 0.2f, 1}};
  for (const auto& rot : rotations) {
    const lfr::lf::Pose truth =
        fx.pose_at(rotation_of(rot[0], {rot[1], rot[2], rot[3]}), 130.0f, 140.0f, 0.45f);
    auto frame = fx.frame(truth);
    const auto r = recogniser->recognise(frame_of(frame, fx.k, true), far_deadline(clock));
    ASSERT_EQ(r.status, lfr::recog::RecognitionStatus::converged);
    const double rot_err = rotation_error_deg(r.pose.rotation, truth.rotation);
    const float trans_err = glm::distance(r.pose.translation, truth.translation);
    good += rot_err < 5.0 && trans_err < 0.01f ? 1 : 0;
    EXPECT_EQ(r.class_id, 0);
    EXPECT_GT(r.ms.total, 0.0);
    std::printf(
        "rotation error %.2f deg, translation error %.1f mm, init %s, %u iterations, ms: find "
        "%.1f prestage %.1f sift %.1f init %.1f refine %.1f total %.1f\n",
        rot_err, 1000.0 * trans_err, std::string(lfr::recog::name(r.init)).c_str(), r.iterations,
        r.ms.find, r.ms.prestage, r.ms.sift, r.ms.initialise, r.ms.refine, r.ms.total);
  }
  EXPECT_GE(good, 3);
}

TEST(Recogniser, StopsAtTheDeadlineWithAPoseNoWorseThanItsStart) {
  auto& fx = fixture();
  lfr::SimulatedClock clock;
  TimedSynthesiser timed(*fx.synthesiser, clock, std::chrono::milliseconds(1));
  lfr::recog::ViewSynthesiser* synth[] = {&timed};
  lfr::recog::RecogniserConfig config = lfr::testing::fixture_config();
  auto recogniser = lfr::recog::Recogniser::create(config, fx.database, synth, clock).value();
  const lfr::lf::Pose truth = fx.pose_at(rotation_of(60.0f, {0, 1, 0.2f}), 170.0f, 110.0f, 0.5f);
  auto frame = fx.frame(truth);
  timed.batches = 0;
  const auto r = recogniser.recognise(frame_of(frame, fx.k, true),
                                      lfr::Deadline::after(clock, std::chrono::milliseconds(5)));
  EXPECT_EQ(r.status, lfr::recog::RecognitionStatus::deadline);
  EXPECT_LE(timed.batches, 8);  // it stopped soon after the deadline
  // Valid: a rotation, in front of the camera.
  EXPECT_NEAR(glm::determinant(r.pose.rotation), 1.0f, 1e-4f);
  EXPECT_GT((r.pose.rotation * fx.object.file.info().centre + r.pose.translation).z, 0.0f);
  // Anytime: never further from the truth than where it started, for a start in the truth's
  // basin. The shape turns freely about its axis (only the texture tells those turns apart),
  // and a start cut short by the deadline may have that turn wrong (seen: 147 degrees off
  // under qemu-aarch64), where a better score need not mean a smaller rotation error.
  const double start_error = rotation_error_deg(r.initial_pose.rotation, truth.rotation);
  if (start_error < 90.0) {
    EXPECT_LE(rotation_error_deg(r.pose.rotation, truth.rotation), start_error + 0.5);
  }
  EXPECT_LE(glm::distance(r.pose.translation, truth.translation),
            glm::distance(r.initial_pose.translation, truth.translation) + 0.002f);
}

TEST(Recogniser, RefusesFramesThatCannotBeRight) {
  auto& fx = fixture();
  lfr::SteadyClock clock;
  lfr::recog::ViewSynthesiser* synth[] = {fx.synthesiser.get()};
  lfr::recog::RecogniserConfig config = lfr::testing::fixture_config();
  auto recogniser = lfr::recog::Recogniser::create(config, fx.database, synth, clock).value();
  auto frame = fx.frame(fx.pose_at(glm::mat3(1.0f), 160.0f, 120.0f, 0.5f));
  auto f = frame_of(frame, fx.k, true);
  f.rgb = f.rgb.first(10);
  EXPECT_EQ(recogniser.recognise(f, far_deadline(clock)).status,
            lfr::recog::RecognitionStatus::invalid_input);
  f = frame_of(frame, fx.k, true);
  f.class_hint = 3;
  EXPECT_EQ(recogniser.recognise(f, far_deadline(clock)).status,
            lfr::recog::RecognitionStatus::invalid_input);
  f = frame_of(frame, fx.k, true);
  f.roi = lfr::recog::Roi{10, 10, 0, 5};
  EXPECT_EQ(recogniser.recognise(f, far_deadline(clock)).status,
            lfr::recog::RecognitionStatus::invalid_input);
  // Two synthesisers for one object: refused at create().
  lfr::recog::ViewSynthesiser* two[] = {fx.synthesiser.get(), fx.synthesiser.get()};
  EXPECT_FALSE(lfr::recog::Recogniser::create(config, fx.database, two, clock));
}

}  // namespace

namespace {

// What a pipeline asks of a degraded frame: each limit takes its stage away, and nothing else.
TEST(Recogniser, LimitsTakeAwayTheRefinementOrThePose) {
  auto& fx = fixture();
  lfr::SteadyClock clock;
  lfr::recog::ViewSynthesiser* synth[] = {fx.synthesiser.get()};
  lfr::recog::RecogniserConfig config = lfr::testing::fixture_config();
  auto recogniser = lfr::recog::Recogniser::create(config, fx.database, synth, clock).value();
  const lfr::lf::Pose truth = fx.pose_at(rotation_of(40.0f, {1, 0, 0.3f}), 150.0f, 125.0f, 0.45f);
  auto frame = fx.frame(truth);
  const auto f = frame_of(frame, fx.k, true);
  const auto full = recogniser.recognise(f, far_deadline(clock));
  ASSERT_EQ(full.status, lfr::recog::RecognitionStatus::converged);

  lfr::recog::RecognitionLimits few;
  few.refine_iterations = 1;
  const auto fewer = recogniser.recognise(f, far_deadline(clock), few);
  EXPECT_EQ(fewer.status, lfr::recog::RecognitionStatus::converged);
  EXPECT_LT(fewer.iterations, full.iterations);

  lfr::recog::RecognitionLimits none;
  none.refine = false;
  const auto unrefined = recogniser.recognise(f, far_deadline(clock), none);
  EXPECT_EQ(unrefined.status, lfr::recog::RecognitionStatus::converged);
  EXPECT_EQ(unrefined.iterations, 0u);
  EXPECT_LT(unrefined.ms.refine, 0.5);  // the clock read twice, nothing between
  EXPECT_EQ(unrefined.pose.translation, unrefined.initial_pose.translation);
  EXPECT_LE(full.score, unrefined.score);

  lfr::recog::RecognitionLimits classes;
  classes.pose = false;
  const auto classified = recogniser.recognise(f, far_deadline(clock), classes);
  EXPECT_EQ(classified.status, lfr::recog::RecognitionStatus::classified);
  EXPECT_EQ(classified.class_id, 0);
  EXPECT_GE(classified.candidate_count, 1u);
  EXPECT_EQ(classified.ms.sift + classified.ms.initialise + classified.ms.refine, 0.0);
  EXPECT_LT(classified.ms.total, unrefined.ms.total);
  // The limits hold for that frame only.
  EXPECT_EQ(recogniser.recognise(f, far_deadline(clock)).iterations, full.iterations);
}

}  // namespace
