#include "lfr/recog/pipeline/frame_processor.hpp"

namespace lfr::recog {

LFR_DEFINE_NAMED_ENUM(Degradation, LFR_RECOG_DEGRADATIONS)

RecognitionLimits limits_for(Degradation level, std::uint32_t reduced_iterations) noexcept {
  RecognitionLimits l;
  switch (level) {
    case Degradation::full:
      break;
    case Degradation::fewer_iterations:
      l.refine_iterations = reduced_iterations;
      break;
    case Degradation::no_refinement:
      l.refine = false;
      break;
    case Degradation::prestage_only:
      l.refine = false;
      l.pose = false;
      break;
  }
  return l;
}

}  // namespace lfr::recog
