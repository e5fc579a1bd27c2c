// The pipeline allocates nothing from start() to stop() (runtime rule: no heap after start):
// over thousands of frames through its queue, workers and result queues, and with the real
// recogniser on the CPU renderer behind two workers.
#include <gtest/gtest.h>

#include "lfr/platform/steady_clock.hpp"
#include "lfr/recog/pipeline/pipeline.hpp"
#include "lfr/testing/allocation_guard.hpp"
#include "pipeline_support.hpp"
#include "recognition_fixture.hpp"

namespace {

using std::chrono::milliseconds;

TEST(PipelineRealTime, ThousandsOfFramesAllocateNothing) {
  lfr::SimulatedClock clock;
  lfr::testing::FakeProcessor a(clock, {}), b(clock, {});
  lfr::recog::FrameProcessor* processors[] = {&a, &b};
  lfr::recog::PipelineConfig config;
  config.max_width = 64;
  config.max_height = 48;
  config.workers = 2;
  auto pipeline = lfr::recog::Pipeline::create(config, processors, clock).value();
  std::vector<std::uint8_t> rgb(3 * 64 * 48, 90);
  std::vector<float> depth(64 * 48, 0.4f);
  lfr::recog::PipelineFrame f;
  f.k = {50.0f, 50.0f, 31.5f, 23.5f, 64, 48};
  f.rgb = rgb;
  f.depth = depth;
  lfr::recog::PipelineResult r;
  lfr::testing::AllocationGuard guard;
  ASSERT_TRUE(pipeline->start());
  std::size_t results = 0;
  for (std::uint32_t i = 0; i < 5000; ++i) {
    f.sequence = i;
    f.captured = clock.now();
    const auto submitted = pipeline->submit(f);  // a full queue is a counted drop here
    if (!submitted) {
      EXPECT_EQ(submitted.error(), lfr::recog::Error::capacity_exceeded);
    }
    if (i % 3 == 2) {
      pipeline->wait_idle();
    }
    while (pipeline->poll(r)) {
      ++results;
    }
    ASSERT_TRUE(clock.advance(milliseconds(33)));
  }
  ASSERT_TRUE(pipeline->stop());
  while (pipeline->poll(r)) {
    ++results;
  }
  EXPECT_EQ(guard.allocations(), 0u);
  const auto& s = pipeline->stats();
  EXPECT_EQ(s.received.value(), 5000u);
  EXPECT_TRUE(s.conserved());
  EXPECT_EQ(results + s.results_lost.value(), s.processed.value());
  EXPECT_GT(s.processed.value(), 4000u);
}

TEST(PipelineRealTime, TheRecogniserBehindTwoWorkersAllocatesNothing) {
  lfr::testing::RecognitionFixture& fx = lfr::testing::shared_recognition_fixture();
  lfr::SteadyClock clock;
  lfr::recog::RecogniserConfig rc = lfr::testing::fixture_config();
  rc.views_per_class = 2;  // small, for speed: the code paths are the same
  rc.rolls = 4;
  rc.levels = {16, 24, 0, 0};
  rc.refine_iterations = 3;
  const std::size_t pixels = std::size_t{fx.k.width} * fx.k.height;
  std::vector<std::unique_ptr<lfr::recog::CpuSynthesiser>> synths;
  std::vector<lfr::recog::Recogniser> recognisers;
  // A database serves one recogniser at a time (its matching has scratch of its own).
  std::vector<lfr::recog::ObjectDatabase> databases(2, fx.database);
  std::vector<std::unique_ptr<lfr::recog::RecogniserProcessor>> processors;
  auto frame = fx.frame(fx.pose_at(lfr::testing::rotation_of(30.0f, {1, 1, 0}), 150, 120, 0.45f));
  for (int w = 0; w < 2; ++w) {
    synths.push_back(std::make_unique<lfr::recog::CpuSynthesiser>(
        lfr::recog::CpuSynthesiser::create(fx.renderer, pixels).value()));
    lfr::recog::ViewSynthesiser* one[] = {synths.back().get()};
    recognisers.push_back(
        lfr::recog::Recogniser::create(rc, databases[static_cast<std::size_t>(w)], one, clock)
            .value());
  }
  for (auto& rec : recognisers) {
    processors.push_back(std::make_unique<lfr::recog::RecogniserProcessor>(rec));
    lfr::recog::RecogniserFrame warm;  // the first call touches what later calls reuse
    warm.k = fx.k;
    warm.rgb = frame.image.rgb;
    warm.depth = frame.image.depth;
    ASSERT_NE(rec.recognise(warm, lfr::Deadline::after(clock, std::chrono::seconds(10))).status,
              lfr::recog::RecognitionStatus::invalid_input);
  }
  lfr::recog::FrameProcessor* ps[] = {processors[0].get(), processors[1].get()};
  lfr::recog::PipelineConfig config;
  config.max_width = fx.k.width;
  config.max_height = fx.k.height;
  config.workers = 2;
  // The longest budget there is: under TSan on a loaded machine a frame has taken ~3.5 s, and a
  // frame the ladder trims (a learned cost close to a 5 s budget did, once) does not converge.
  config.latency_budget = std::chrono::seconds(60);
  auto pipeline = lfr::recog::Pipeline::create(config, ps, clock).value();
  lfr::recog::PipelineFrame f;
  f.k = fx.k;
  f.rgb = frame.image.rgb;
  lfr::recog::PipelineResult r;
  std::size_t located = 0;
  lfr::testing::AllocationGuard guard;
  ASSERT_TRUE(pipeline->start());
  constexpr std::uint32_t kFrames = 150;  // ~0.1 s each here, several under the sanitizers
  for (std::uint32_t i = 0; i < kFrames; ++i) {
    // RGB + depth, RGB only, and the ROI given, in turn.
    f.depth = i % 3 == 1 ? std::span<const float>() : std::span<const float>(frame.image.depth);
    f.roi = i % 3 == 2 ? std::optional<lfr::recog::Roi>(frame.roi) : std::nullopt;
    f.sequence = i;
    f.captured = clock.now();
    ASSERT_TRUE(pipeline->submit(f));
    if (i % 2 == 1) {
      pipeline->wait_idle();  // two frames at a time, one per worker
    }
    while (pipeline->poll(r)) {
      located += r.recognition.status == lfr::recog::RecognitionStatus::converged ? 1 : 0;
    }
  }
  ASSERT_TRUE(pipeline->stop());
  while (pipeline->poll(r)) {
    located += r.recognition.status == lfr::recog::RecognitionStatus::converged ? 1 : 0;
  }
  EXPECT_EQ(guard.allocations(), 0u);
  const auto& s = pipeline->stats();
  EXPECT_EQ(s.processed.value(), kFrames);
  EXPECT_TRUE(s.conserved());
  EXPECT_EQ(located, kFrames);
}

}  // namespace
