#pragma once
// What the pipeline expects each stage of a recognition to cost, and how it learns: each
// estimate starts from the configuration and follows the frames' measured stage times, rising
// at once half-way to a slower sample (a frame planned on too small a budget is late) and
// sinking by a sixteenth toward a faster one (one quick frame is not yet a trend). The stage
// the deadline cut short (the last that ran) teaches nothing: the recogniser's stages are
// anytime and take the time they are given, so a cut one's time says nothing of its need
// (raising on it made every estimate climb to the budget) — unless it was the match and the
// frame overran its deadline: the first batch of initial poses runs whole, so the match's
// time is then a floor of its need and raises the estimate (without this, a deadline too
// short for matching kept choosing a level whose frames all came late). A refinement that
// overran only finished its last batch, and says nothing of its need. The stages before the
// cut one ran whole and teach as usual. A stage a
// degraded frame skipped drifts back toward its configured start (and is measured again once
// a frame runs it), so that the pipeline climbs back up the ladder after an overload.
//
// Not thread-safe: the pipeline updates and reads it under its lock.

#include <array>
#include <chrono>

#include "lfr/platform/clock.hpp"
#include "lfr/recog/pipeline/frame_processor.hpp"
#include "lfr/recog/pose/recogniser.hpp"

namespace lfr::recog {

struct StageBudgets {
  Duration front{std::chrono::milliseconds(4)};            // finding the object, pre-stage
  Duration match{std::chrono::milliseconds(12)};           // SIFT, matching, initial poses
  Duration refine{std::chrono::milliseconds(24)};          // the whole refinement
  Duration reduced_refine{std::chrono::milliseconds(10)};  // with fewer iterations
};

class StageEstimates {
 public:
  explicit StageEstimates(const StageBudgets& initial) noexcept : b_(initial), initial_(initial) {}

  // What a frame is expected to cost at `level`.
  [[nodiscard]] Duration cost(Degradation level) const noexcept;
  // The first level, from `full` down, expected to fit in `available`; false when not even
  // the pre-stage does.
  [[nodiscard]] bool choose(Duration available, Degradation& level) const noexcept;
  // A frame that ran at `level` and took `ms` per stage (cut short by its deadline or not;
  // overran: cut short, and finished past its deadline all the same).
  void learn(Degradation level, const RecognitionTimes& ms, bool cut_short,
             bool overran = false) noexcept;

  [[nodiscard]] const StageBudgets& budgets() const noexcept { return b_; }

 private:
  StageBudgets b_;
  StageBudgets initial_;
};

}  // namespace lfr::recog
