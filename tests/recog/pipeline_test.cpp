// The pipeline's scheduling on simulated time: every frame accounted for, earliest deadline
// first, the degradation ladder walked in order, frames dropped with the right reason, the
// stage estimates learned from the frames.
#include "lfr/recog/pipeline/pipeline.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "lfr/testing/named_enum_checks.hpp"
#include "pipeline_support.hpp"

namespace {

using lfr::Duration;
using lfr::SimulatedClock;
using lfr::Timestamp;
using lfr::hal::DropReason;
using lfr::recog::Degradation;
using lfr::recog::Pipeline;
using lfr::recog::PipelineConfig;
using lfr::recog::PipelineFrame;
using lfr::recog::PipelineResult;
using lfr::testing::FakeProcessor;
using lfr::testing::StageCosts;
using std::chrono::milliseconds;

constexpr std::uint32_t kWidth = 32;
constexpr std::uint32_t kHeight = 24;

struct Rig {
  SimulatedClock clock{Timestamp(std::chrono::seconds(1))};
  FakeProcessor processor;
  std::unique_ptr<Pipeline> pipeline;
  std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(3 * kWidth * kHeight, 128);
  std::vector<float> depth = std::vector<float>(kWidth * kHeight, 0.5f);

  explicit Rig(PipelineConfig config = small_config(), StageCosts costs = {})
      : processor(clock, costs) {
    lfr::recog::FrameProcessor* p[] = {&processor};
    pipeline = Pipeline::create(config, p, clock).value();
  }
  static PipelineConfig small_config() {
    PipelineConfig c;
    c.max_width = kWidth;
    c.max_height = kHeight;
    c.adapt = false;
    return c;
  }
  // A frame captured `age` before now.
  [[nodiscard]] PipelineFrame frame(std::uint32_t sequence, Duration age = Duration::zero()) {
    PipelineFrame f;
    f.k = {40.0f, 40.0f, 15.5f, 11.5f, kWidth, kHeight};
    f.rgb = rgb;
    f.depth = depth;
    f.sequence = sequence;
    f.captured = clock.now() - age;
    return f;
  }
  std::vector<PipelineResult> results() {
    std::vector<PipelineResult> out;
    PipelineResult r;
    while (pipeline->poll(r)) {
      out.push_back(r);
    }
    return out;
  }
};

template <typename Change>
bool bad_config_is_refused(Change change) {
  SimulatedClock clock;
  FakeProcessor processor(clock, {});
  lfr::recog::FrameProcessor* one[] = {&processor};
  PipelineConfig c = Rig::small_config();
  change(c);
  return !Pipeline::create(c, one, clock).has_value();
}

TEST(Pipeline, EveryFrameIsProcessedAtFullWhenTimeAllows) {
  Rig rig;
  ASSERT_TRUE(rig.pipeline->start());
  for (std::uint32_t i = 0; i < 20; ++i) {
    ASSERT_TRUE(rig.pipeline->submit(rig.frame(i)));
    rig.pipeline->wait_idle();
    ASSERT_TRUE(rig.clock.advance(milliseconds(33)));
  }
  ASSERT_TRUE(rig.pipeline->stop());
  const auto& s = rig.pipeline->stats();
  EXPECT_EQ(s.received.value(), 20u);
  EXPECT_EQ(s.processed.value(), 20u);
  EXPECT_TRUE(s.conserved());
  EXPECT_EQ(s.levels[0].value(), 20u);
  EXPECT_EQ(s.deadline_misses.value(), 0u);
  const auto results = rig.results();
  ASSERT_EQ(results.size(), 20u);
  for (std::uint32_t i = 0; i < 20; ++i) {
    EXPECT_EQ(results[i].sequence, i);
    EXPECT_EQ(results[i].degradation, Degradation::full);
    EXPECT_FALSE(results[i].late);
    // 4 + 12 + 24 ms of work, started at once.
    EXPECT_EQ(results[i].finished - results[i].captured, milliseconds(40));
    EXPECT_EQ(results[i].deadline - results[i].captured, milliseconds(100));
  }
}

TEST(Pipeline, TakesTheEarliestDeadlineFirst) {
  Rig rig;
  ASSERT_TRUE(rig.pipeline->start());
  rig.processor.close();
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(0)));
  rig.processor.wait_entered(1);  // the worker holds frame 0; the rest queue behind it
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(1, milliseconds(0))));
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(2, milliseconds(20))));
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(3, milliseconds(10))));
  rig.processor.open();
  rig.pipeline->wait_idle();
  ASSERT_TRUE(rig.pipeline->stop());
  const auto results = rig.results();
  ASSERT_EQ(results.size(), 4u);
  EXPECT_EQ(results[0].sequence, 0u);
  EXPECT_EQ(results[1].sequence, 2u);  // captured first: nearest deadline
  EXPECT_EQ(results[2].sequence, 3u);
  EXPECT_EQ(results[3].sequence, 1u);
  EXPECT_TRUE(rig.pipeline->stats().conserved());
}

TEST(Pipeline, DegradesInOrderAsTheTimeLeftShrinks) {
  Rig rig;  // estimates fixed at 4 / 12 / 24 / 10 ms: full 40, fewer 26, none 16, pre-stage 4
  ASSERT_TRUE(rig.pipeline->start());
  struct Case {
    Duration age;
    Degradation level;
  };
  // 100 ms budget, 1 ms margin: left = 99 ms - age.
  const Case cases[] = {{milliseconds(50), Degradation::full},
                        {milliseconds(70), Degradation::fewer_iterations},
                        {milliseconds(80), Degradation::no_refinement},
                        {milliseconds(90), Degradation::prestage_only}};
  std::uint32_t seq = 0;
  for (const Case& c : cases) {
    ASSERT_TRUE(rig.pipeline->submit(rig.frame(seq++, c.age)));
    rig.pipeline->wait_idle();
    const auto results = rig.results();
    ASSERT_EQ(results.size(), 1u);
    EXPECT_EQ(results[0].degradation, c.level) << name(c.level);
    EXPECT_FALSE(results[0].late);
    const auto limits = rig.processor.last_limits();
    EXPECT_EQ(limits.refine_iterations, c.level == Degradation::fewer_iterations ? 8u : 0u);
    EXPECT_EQ(limits.refine, c.level <= Degradation::fewer_iterations);
    EXPECT_EQ(limits.pose, c.level != Degradation::prestage_only);
  }
  // 3 ms left: not even the pre-stage fits.
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(seq++, milliseconds(96))));
  rig.pipeline->wait_idle();
  EXPECT_TRUE(rig.results().empty());
  ASSERT_TRUE(rig.pipeline->stop());
  const auto& s = rig.pipeline->stats();
  EXPECT_EQ(s.dropped_for(DropReason::deadline_missed), 1u);
  EXPECT_EQ(s.degraded(), 3u);
  EXPECT_EQ(s.processed.value(), 4u);
  EXPECT_TRUE(s.conserved());
}

TEST(Pipeline, AFrameTheDeadlineCatchesIsCutShortNotLate) {
  StageCosts slow;
  slow.refine = milliseconds(500);
  Rig rig(Rig::small_config(), slow);
  ASSERT_TRUE(rig.pipeline->start());
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(0)));
  rig.pipeline->wait_idle();
  ASSERT_TRUE(rig.pipeline->stop());
  const auto results = rig.results();
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(results[0].cut_short);
  EXPECT_FALSE(results[0].late);
  EXPECT_EQ(results[0].finished, results[0].deadline - milliseconds(1));  // the margin
  EXPECT_EQ(rig.pipeline->stats().cut_short.value(), 1u);
}

TEST(Pipeline, TheWorkBudgetEndsAFrameBeforeItsDeadline) {
  PipelineConfig config = Rig::small_config();
  config.work_budget = milliseconds(30);  // less than the 40 ms full costs: fewer iterations
  StageCosts slow;
  slow.refine = milliseconds(500);
  Rig rig(config, slow);
  ASSERT_TRUE(rig.pipeline->start());
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(0)));
  rig.pipeline->wait_idle();
  ASSERT_TRUE(rig.pipeline->stop());
  const auto results = rig.results();
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].degradation, Degradation::fewer_iterations);
  EXPECT_TRUE(results[0].cut_short);
  EXPECT_EQ(results[0].finished - results[0].started, milliseconds(30));
  EXPECT_FALSE(results[0].late);
  EXPECT_TRUE(bad_config_is_refused([](PipelineConfig& c) { c.work_budget = -milliseconds(1); }));
}

TEST(Pipeline, FramesThatExpireWhileQueuedAreDroppedAsMissed) {
  Rig rig;
  ASSERT_TRUE(rig.pipeline->start());
  rig.processor.close();
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(0)));
  rig.processor.wait_entered(1);
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(1)));
  ASSERT_TRUE(rig.clock.advance(milliseconds(150)));  // frame 1's deadline passes meanwhile
  rig.processor.open();
  rig.pipeline->wait_idle();
  ASSERT_TRUE(rig.pipeline->stop());
  const auto& s = rig.pipeline->stats();
  EXPECT_EQ(s.processed.value(), 1u);
  EXPECT_EQ(s.dropped_for(DropReason::deadline_missed), 1u);
  EXPECT_EQ(s.deadline_misses.value(), 1u);  // frame 0 itself finished late
  EXPECT_TRUE(s.conserved());
}

TEST(Pipeline, AFullQueueRefusesTheNewFrame) {
  PipelineConfig config = Rig::small_config();
  config.queue = 2;
  Rig rig(config);
  ASSERT_TRUE(rig.pipeline->start());
  rig.processor.close();
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(0)));
  rig.processor.wait_entered(1);
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(1)));
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(2)));
  const auto refused = rig.pipeline->submit(rig.frame(3));
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error(), lfr::recog::Error::capacity_exceeded);
  rig.processor.open();
  rig.pipeline->wait_idle();
  ASSERT_TRUE(rig.pipeline->stop());
  const auto& s = rig.pipeline->stats();
  EXPECT_EQ(s.received.value(), 4u);
  EXPECT_EQ(s.processed.value(), 3u);
  EXPECT_EQ(s.dropped_for(DropReason::pool_exhausted), 1u);
  EXPECT_EQ(s.queue_high_water.load(), 2u);
  EXPECT_TRUE(s.conserved());
}

TEST(Pipeline, StopDropsWhatIsStillQueuedAndLetsTheRunningFrameFinish) {
  Rig rig;
  ASSERT_TRUE(rig.pipeline->start());
  rig.processor.close();
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(0)));
  rig.processor.wait_entered(1);
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(1)));
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(2)));
  std::thread stopper([&] { ASSERT_TRUE(rig.pipeline->stop()); });
  const auto& s = rig.pipeline->stats();
  while (s.dropped_for(DropReason::stopped) < 2) {
    std::this_thread::yield();  // stop() drops the queue first, then waits for frame 0
  }
  EXPECT_EQ(s.processed.value(), 0u);
  rig.processor.open();
  stopper.join();
  EXPECT_EQ(s.processed.value(), 1u);
  EXPECT_TRUE(s.conserved());
  // Stopped, it takes nothing and counts nothing; started again, it works again.
  EXPECT_EQ(rig.pipeline->submit(rig.frame(3)).error(), lfr::recog::Error::wrong_state);
  EXPECT_EQ(s.received.value(), 3u);
  ASSERT_TRUE(rig.pipeline->start());
  EXPECT_EQ(rig.pipeline->start().error(), lfr::recog::Error::wrong_state);
  ASSERT_TRUE(rig.pipeline->submit(rig.frame(4)));
  rig.pipeline->wait_idle();
  ASSERT_TRUE(rig.pipeline->stop());
  EXPECT_EQ(s.processed.value(), 2u);
  EXPECT_TRUE(s.conserved());
}

TEST(Pipeline, RefusesFramesAndConfigurationsOutOfRange) {
  Rig rig;
  ASSERT_TRUE(rig.pipeline->start());
  PipelineFrame wide = rig.frame(0);
  wide.k.width = kWidth * 2;  // larger than configured, and spans that do not match it
  EXPECT_EQ(rig.pipeline->submit(wide).error(), lfr::recog::Error::invalid_input);
  PipelineFrame short_depth = rig.frame(1);
  short_depth.depth = short_depth.depth.first(10);
  EXPECT_EQ(rig.pipeline->submit(short_depth).error(), lfr::recog::Error::invalid_input);
  PipelineFrame rgb_only = rig.frame(2);
  rgb_only.depth = {};
  EXPECT_TRUE(rig.pipeline->submit(rgb_only));
  rig.pipeline->wait_idle();
  ASSERT_TRUE(rig.pipeline->stop());
  EXPECT_EQ(rig.pipeline->stats().dropped_for(DropReason::wrong_geometry), 2u);
  EXPECT_TRUE(rig.pipeline->stats().conserved());

  const auto bad = [](auto change) { return bad_config_is_refused(change); };
  EXPECT_TRUE(bad([](PipelineConfig& c) { c.workers = 2; }));  // one processor given
  EXPECT_TRUE(bad([](PipelineConfig& c) { c.queue = 0; }));
  EXPECT_TRUE(bad([](PipelineConfig& c) { c.frame_rate_hz = 0.0; }));
  EXPECT_TRUE(bad([](PipelineConfig& c) { c.latency_budget = -milliseconds(1); }));
  EXPECT_TRUE(bad([](PipelineConfig& c) { c.reduced_iterations = 0; }));
  EXPECT_TRUE(bad([](PipelineConfig& c) { c.priority = 100; }));
  EXPECT_TRUE(bad([](PipelineConfig& c) {
    c.cpu_count = 1;
    c.cpus[0] = -1;
  }));
  EXPECT_FALSE(bad([](PipelineConfig&) {}));
}

TEST(Pipeline, AZeroBudgetMeansOneFramePeriodPerWorker) {
  PipelineConfig config = Rig::small_config();
  config.latency_budget = Duration::zero();
  config.frame_rate_hz = 25.0;
  Rig rig(config);
  EXPECT_EQ(rig.pipeline->latency_budget(), milliseconds(40));
}

TEST(Pipeline, ResultsGoToTheCallbackWhenThereIsOne) {
  struct Seen {
    std::atomic<int> count{0};
  } seen;
  PipelineConfig config = Rig::small_config();
  config.on_result = [](void* c, const PipelineResult&) {
    static_cast<Seen*>(c)->count.fetch_add(1);
  };
  config.on_result_context = &seen;
  Rig rig(config);
  ASSERT_TRUE(rig.pipeline->start());
  for (std::uint32_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(rig.pipeline->submit(rig.frame(i)));
    rig.pipeline->wait_idle();
  }
  ASSERT_TRUE(rig.pipeline->stop());
  EXPECT_EQ(seen.count.load(), 3);
  EXPECT_TRUE(rig.results().empty());
}

TEST(Pipeline, TheWorkersReportTheirSetup) {
  PipelineConfig config = Rig::small_config();
  config.cpu_count = 1;
  config.cpus[0] = 0;
  Rig rig(config);
  const auto reports = rig.pipeline->thread_reports();
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_NE(reports[0].name.outcome, lfr::SetupOutcome::not_requested);
  EXPECT_NE(reports[0].affinity.outcome, lfr::SetupOutcome::not_requested);
}

TEST(Pipeline, LearnsStageCostsAndClimbsBackAfterAnOverload) {
  PipelineConfig config = Rig::small_config();
  config.adapt = true;
  StageCosts slow;
  slow.match = milliseconds(60);  // full now costs 88 ms against the configured 40
  Rig rig(config, slow);
  ASSERT_TRUE(rig.pipeline->start());
  for (std::uint32_t i = 0; i < 40; ++i) {
    ASSERT_TRUE(rig.pipeline->submit(rig.frame(i, milliseconds(30))));  // 69 ms left
    rig.pipeline->wait_idle();
  }
  const auto learned = rig.pipeline->budgets();
  EXPECT_GT(learned.match, milliseconds(50));
  EXPECT_LE(learned.match, milliseconds(60));
  const auto& s = rig.pipeline->stats();
  // The first two frames ran at full on the estimates (40, then 64 ms) and were cut short;
  // once the estimate had learned, full no longer fit in 69 ms and the frames ran degraded.
  EXPECT_EQ(s.levels[0].value(), 2u);
  EXPECT_EQ(s.cut_short.value(), 4u);  // two at full, two with fewer iterations
  EXPECT_EQ(s.deadline_misses.value(), 0u);
  EXPECT_GE(s.degraded(), 35u);
  ASSERT_TRUE(rig.pipeline->stop());
  EXPECT_TRUE(s.conserved());
}

// Matching needs 30 ms it cannot cut (its first batch), the deadline gives 28: after the
// frames that came late teach the estimate that floor, the ladder stops choosing a level whose
// frames all come late, and tries it again only now and then (as the skipped stage relaxes).
TEST(Pipeline, AStageThatCannotStopInTimeTeachesItsFloor) {
  PipelineConfig config = Rig::small_config();
  config.adapt = true;
  config.latency_budget = milliseconds(28);
  StageCosts floor;
  floor.match = milliseconds(30);
  floor.match_floor = milliseconds(30);
  Rig rig(config, floor);
  ASSERT_TRUE(rig.pipeline->start());
  std::size_t overran = 0;
  for (std::uint32_t i = 0; i < 60; ++i) {
    ASSERT_TRUE(rig.pipeline->submit(rig.frame(i)));
    rig.pipeline->wait_idle();
    for (const PipelineResult& r : rig.results()) {
      overran += r.finished - r.started > milliseconds(28) ? 1 : 0;
    }
  }
  ASSERT_TRUE(rig.pipeline->stop());
  const auto& s = rig.pipeline->stats();
  EXPECT_GE(rig.pipeline->budgets().match, milliseconds(20));
  EXPECT_GE(s.levels[static_cast<std::size_t>(Degradation::prestage_only)].value(), 45u);
  EXPECT_GE(overran, 2u);  // the frames that taught it
  EXPECT_LE(overran, 12u);
  EXPECT_TRUE(s.conserved());
}

TEST(Pipeline, FramesWithNothingToFindTeachNoCosts) {
  PipelineConfig config = Rig::small_config();
  config.adapt = true;
  StageCosts empty;
  empty.front = milliseconds(1);
  empty.empty_scene = true;
  Rig rig(config, empty);
  ASSERT_TRUE(rig.pipeline->start());
  for (std::uint32_t i = 0; i < 10; ++i) {
    ASSERT_TRUE(rig.pipeline->submit(rig.frame(i)));
    rig.pipeline->wait_idle();
  }
  ASSERT_TRUE(rig.pipeline->stop());
  const auto b = rig.pipeline->budgets();
  EXPECT_EQ(b.front, milliseconds(4));  // as configured: the empty frames said nothing
  EXPECT_EQ(b.refine, milliseconds(24));
  EXPECT_EQ(rig.pipeline->stats().processed.value(), 10u);
}

TEST(Pipeline, AFrameWithoutACaptureTimeCountsFromItsSubmission) {
  Rig rig;
  ASSERT_TRUE(rig.pipeline->start());
  PipelineFrame f = rig.frame(0);
  f.captured = Timestamp{};
  const Timestamp submitted = rig.clock.now();
  ASSERT_TRUE(rig.pipeline->submit(f));
  rig.pipeline->wait_idle();
  ASSERT_TRUE(rig.pipeline->stop());
  const auto results = rig.results();
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].captured, submitted);
  EXPECT_EQ(results[0].degradation, Degradation::full);
}

TEST(StageEstimates, RiseHalfWayAtOnceSinkSlowlyIgnoreTheCutStageAndRelaxWhenSkipped) {
  lfr::recog::StageBudgets start;
  lfr::recog::StageEstimates e(start);
  lfr::recog::RecognitionTimes ms;
  ms.find = 2.0;
  ms.prestage = 6.0;  // front 8 ms against 4
  ms.sift = 10.0;
  ms.initialise = 2.0;  // match 12: unchanged
  ms.refine = 8.0;      // refine 8 against 24
  e.learn(Degradation::full, ms, false);
  EXPECT_EQ(e.budgets().front, milliseconds(6));
  EXPECT_EQ(e.budgets().match, milliseconds(12));
  EXPECT_EQ(e.budgets().refine, milliseconds(23));  // 24 - 16/16
  e.learn(Degradation::full, ms, true);             // cut short: only ever up
  EXPECT_EQ(e.budgets().refine, milliseconds(23));
  // A refinement that overran its cut finished a batch: still nothing from it.
  ms.refine = 33.0;
  e.learn(Degradation::full, ms, true, true);
  EXPECT_EQ(e.budgets().refine, milliseconds(23));
  // A match cut short that overran far ran its first batch whole: a floor, so it raises.
  ms.refine = 0.0;
  ms.initialise = 22.0;  // match 32 against 12
  e.learn(Degradation::no_refinement, ms, true, true);
  EXPECT_EQ(e.budgets().match, milliseconds(22));
  ms.initialise = 0.0;  // match 10: a floor below the estimate says nothing
  e.learn(Degradation::no_refinement, ms, true, true);
  EXPECT_EQ(e.budgets().match, milliseconds(22));
  ms.initialise = 2.0;
  ms.refine = 8.0;
  // Pre-stage only: the skipped stages relax toward the start (not below it).
  lfr::recog::StageEstimates f(start);
  ms.refine = 56.0;
  f.learn(Degradation::full, ms, false);
  EXPECT_EQ(f.budgets().refine, milliseconds(40));
  f.learn(Degradation::prestage_only, ms, false);
  EXPECT_EQ(f.budgets().refine, Duration(milliseconds(40)) - Duration(milliseconds(16)) / 32);
  Degradation level = Degradation::full;
  EXPECT_FALSE(f.choose(milliseconds(5), level));
  EXPECT_TRUE(f.choose(f.cost(Degradation::no_refinement), level));
  EXPECT_EQ(level, Degradation::no_refinement);
}

TEST(Degradation, EveryValueHasItsOwnNameAndMessage) {
  lfr::testing::expect_complete_named_enum<Degradation>();
}

}  // namespace
