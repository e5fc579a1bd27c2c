#pragma once
// A FrameProcessor for the pipeline's tests: it costs what it is told per stage, on a
// SimulatedClock it advances itself (so every deadline decision is exact), stops at the
// deadline as the recogniser does, and can be held at a gate so that a test lines up the
// queue behind it.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

#include "lfr/platform/panic.hpp"
#include "lfr/platform/simulated_clock.hpp"
#include "lfr/recog/pipeline/pipeline.hpp"

namespace lfr::testing {

using std::chrono::milliseconds;

struct StageCosts {
  Duration front = milliseconds(4);
  Duration match = milliseconds(12);
  // Of the match, what runs whole even past the deadline (the recogniser's first batch of
  // initial poses, without which there is no pose at all).
  Duration match_floor = Duration::zero();
  Duration refine = milliseconds(24);  // at the configuration's iterations
  std::uint32_t iterations = 30;       // those iterations: fewer cost proportionally less
  bool empty_scene = false;            // nothing to find: no_match after the pre-stage
};

class FakeProcessor final : public recog::FrameProcessor {
 public:
  FakeProcessor(SimulatedClock& clock, StageCosts costs) noexcept : clock_(&clock), costs_(costs) {}

  recog::Recognition process(const recog::RecogniserFrame& frame, const Deadline& deadline,
                             const recog::RecognitionLimits& limits) noexcept override {
    {
      std::unique_lock lock(mutex_);
      ++entered_;
      entered_cv_.notify_all();
      gate_cv_.wait(lock, [&] { return open_; });
      last_limits_ = limits;
      last_width_ = frame.k.width;
    }
    recog::Recognition r;
    r.status = recog::RecognitionStatus::converged;
    r.ms.find = spend(costs_.front / 2, deadline);
    r.ms.prestage = spend(costs_.front - costs_.front / 2, deadline);
    if (costs_.empty_scene) {
      r.status = recog::RecognitionStatus::no_match;
      return r;
    }
    if (!limits.pose) {
      r.status = recog::RecognitionStatus::classified;
      return r;
    }
    r.ms.sift =
        spend(costs_.match - costs_.match_floor, deadline) + spend_whole(costs_.match_floor);
    if (deadline.expired(*clock_)) {
      r.status = recog::RecognitionStatus::deadline;
      return r;
    }
    if (limits.refine) {
      const std::uint32_t n = limits.refine_iterations > 0
                                  ? std::min(limits.refine_iterations, costs_.iterations)
                                  : costs_.iterations;
      const Duration want = costs_.refine * n / costs_.iterations;
      r.ms.refine = spend(want, deadline);
      if (deadline.expired(*clock_)) {
        r.status = recog::RecognitionStatus::deadline;
      }
    }
    return r;
  }

  // Frames wait in process() until open() (all do when the gate starts open).
  void close() noexcept {
    const std::lock_guard lock(mutex_);
    open_ = false;
  }
  void open() noexcept {
    {
      const std::lock_guard lock(mutex_);
      open_ = true;
    }
    gate_cv_.notify_all();
  }
  // Blocks until `n` frames have entered process() in all.
  void wait_entered(std::size_t n) noexcept {
    std::unique_lock lock(mutex_);
    entered_cv_.wait(lock, [&] { return entered_ >= n; });
  }
  [[nodiscard]] recog::RecognitionLimits last_limits() noexcept {
    const std::lock_guard lock(mutex_);
    return last_limits_;
  }

 private:
  // Advances the clock by `cost`, or to the deadline if that comes first; milliseconds spent.
  double spend(Duration cost, const Deadline& deadline) noexcept {
    const Duration d = std::min(cost, deadline.remaining(*clock_));
    const auto moved = clock_->advance(d);
    LFR_ASSERT(moved.has_value(), "a step of zero or more is always taken");
    return std::chrono::duration<double, std::milli>(d).count();
  }
  double spend_whole(Duration cost) noexcept {
    const auto moved = clock_->advance(cost);
    LFR_ASSERT(moved.has_value(), "a step of zero or more is always taken");
    return std::chrono::duration<double, std::milli>(cost).count();
  }

  SimulatedClock* clock_;
  StageCosts costs_;
  std::mutex mutex_;
  std::condition_variable gate_cv_;
  std::condition_variable entered_cv_;
  bool open_ = true;
  std::size_t entered_ = 0;
  recog::RecognitionLimits last_limits_{};
  std::uint32_t last_width_ = 0;
};

}  // namespace lfr::testing
