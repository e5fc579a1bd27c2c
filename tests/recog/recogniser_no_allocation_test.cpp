// recognise() allocates nothing, frame after frame (runtime rule: no heap after start): every
// stage (finding the object, pre-stage, SIFT, matching, PnP, initial poses, refinement).
#include <gtest/gtest.h>

#include "lfr/platform/steady_clock.hpp"
#include "lfr/testing/allocation_guard.hpp"
#include "recognition_fixture.hpp"

namespace {

TEST(RecogniserRealTime, FramesAllocateNothing) {
  lfr::testing::RecognitionFixture fx;
  lfr::SteadyClock clock;
  lfr::recog::ViewSynthesiser* synth[] = {fx.synthesiser.get()};
  lfr::recog::RecogniserConfig config = lfr::testing::fixture_config();
  config.views_per_class = 2;  // small, for speed: the code paths are the same
  config.rolls = 4;
  config.levels = {16, 24, 0, 0};
  config.refine_iterations = 3;
  auto recogniser = lfr::recog::Recogniser::create(config, fx.database, synth, clock).value();
  std::vector<lfr::testing::RecognitionFixture::Frame> frames;
  for (int i = 0; i < 4; ++i) {
    frames.push_back(fx.frame(fx.pose_at(lfr::testing::rotation_of(40.0f * float(i), {1, 1, 0}),
                                         120.0f + 20.0f * float(i), 120.0f, 0.45f)));
  }
  const auto frame_of = [&](const lfr::testing::RecognitionFixture::Frame& f, int variant) {
    lfr::recog::RecogniserFrame frame;
    frame.k = fx.k;
    frame.rgb = f.image.rgb;
    if (variant != 1) {
      frame.depth = f.image.depth;  // variant 1: RGB only
    }
    if (variant != 2) {
      frame.roi = f.roi;  // variant 2: the object found by depth
    }
    return frame;
  };
  const auto deadline = [&] { return lfr::Deadline::after(clock, std::chrono::seconds(100)); };
  const auto warm = recogniser.recognise(frame_of(frames[0], 0), deadline());  // warm-up
  ASSERT_NE(warm.status, lfr::recog::RecognitionStatus::invalid_input);
  lfr::testing::AllocationGuard guard;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    for (int variant = 0; variant < 3; ++variant) {
      const auto r = recogniser.recognise(frame_of(frames[i], variant), deadline());
      EXPECT_NE(r.status, lfr::recog::RecognitionStatus::invalid_input);
    }
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
