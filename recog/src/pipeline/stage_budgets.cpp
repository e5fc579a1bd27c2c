#include "lfr/recog/pipeline/stage_budgets.hpp"

#include <chrono>

namespace lfr::recog {
namespace {

Duration from_ms(double ms) noexcept {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double, std::milli>(ms));
}

// Half-way up at once, a sixteenth of the way down; from a stage that was cut, nothing, or
// only up when it overran its cut (its time is then a floor of its need).
void follow(Duration& estimate, Duration sample, bool cut, bool overran = false) noexcept {
  if (cut && (!overran || sample <= estimate)) {
    return;
  }
  if (sample > estimate) {
    estimate += (sample - estimate) / 2;
  } else {
    estimate -= (estimate - sample) / 16;
  }
}

// A stage the level skipped: back a thirty-second of the way to where it started, so that
// after an overload the ladder is climbed again (and measured again) rather than stuck.
void relax(Duration& estimate, Duration initial) noexcept {
  if (estimate > initial) {
    estimate -= (estimate - initial) / 32;
  }
}

}  // namespace

Duration StageEstimates::cost(Degradation level) const noexcept {
  switch (level) {
    case Degradation::full:
      return b_.front + b_.match + b_.refine;
    case Degradation::fewer_iterations:
      return b_.front + b_.match + b_.reduced_refine;
    case Degradation::no_refinement:
      return b_.front + b_.match;
    case Degradation::prestage_only:
      return b_.front;
  }
  return b_.front;
}

bool StageEstimates::choose(Duration available, Degradation& level) const noexcept {
  for (const Degradation l : kAllDegradations) {
    if (cost(l) <= available) {
      level = l;
      return true;
    }
  }
  return false;
}

void StageEstimates::learn(Degradation level, const RecognitionTimes& ms, bool cut_short,
                           bool overran) noexcept {
  // The deadline cuts the stage that was running, the last one with time; those before it
  // ran whole. A refinement with no time at all was never begun: the stage before it was cut.
  // Only the match has a floor (its first batch of initial poses runs whole): a refinement
  // that overran ran one batch of renders past its cut, which says nothing of what it needs.
  const bool refined = level <= Degradation::fewer_iterations && ms.refine > 0.0;
  const bool match_cut = cut_short && !refined;
  follow(b_.front, from_ms(ms.find + ms.prestage),
         cut_short && level == Degradation::prestage_only);
  if (level == Degradation::prestage_only) {
    relax(b_.match, initial_.match);
  } else {
    follow(b_.match, from_ms(ms.sift + ms.initialise), match_cut, overran);
  }
  if (level == Degradation::full && refined) {
    follow(b_.refine, from_ms(ms.refine), cut_short);
  } else if (level != Degradation::full) {
    relax(b_.refine, initial_.refine);
  }
  if (level == Degradation::fewer_iterations && refined) {
    follow(b_.reduced_refine, from_ms(ms.refine), cut_short);
  } else if (level != Degradation::fewer_iterations) {
    relax(b_.reduced_refine, initial_.reduced_refine);
  }
}

}  // namespace lfr::recog
