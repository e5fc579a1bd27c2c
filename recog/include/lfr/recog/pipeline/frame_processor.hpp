#pragma once
// What a pipeline worker runs for one frame, and how much of it: the degradation ladder a
// scheduler walks down when a frame cannot have the whole recognition before its deadline.

#include <cstddef>
#include <cstdint>

#include "lfr/platform/deadline.hpp"
#include "lfr/platform/named_enum.hpp"
#include "lfr/recog/pose/recogniser.hpp"

namespace lfr::recog {

// In the order a late frame is degraded: each level skips more than the one before.
#define LFR_RECOG_DEGRADATIONS(X)                                                  \
  X(full, "the whole recognition")                                                 \
  X(fewer_iterations, "the refinement capped at the reduced number of iterations") \
  X(no_refinement, "the best initial pose, not refined")                           \
  X(prestage_only, "the pre-stage's classes only, no pose")
LFR_DECLARE_NAMED_ENUM(Degradation, std::uint8_t, LFR_RECOG_DEGRADATIONS);
inline constexpr std::size_t kDegradations = kAllDegradations.size();

// The recogniser's limits for a level (`reduced_iterations` for fewer_iterations).
[[nodiscard]] RecognitionLimits limits_for(Degradation level,
                                           std::uint32_t reduced_iterations) noexcept;

// One per worker thread, called on that thread only. Must not allocate or block.
class FrameProcessor {
 public:
  FrameProcessor() = default;
  FrameProcessor(const FrameProcessor&) = delete;
  FrameProcessor& operator=(const FrameProcessor&) = delete;
  virtual ~FrameProcessor() = default;

  virtual Recognition process(const RecogniserFrame& frame, const Deadline& deadline,
                              const RecognitionLimits& limits) noexcept = 0;

 protected:
  FrameProcessor(FrameProcessor&&) noexcept = default;
  FrameProcessor& operator=(FrameProcessor&&) noexcept = default;
};

// Over a Recogniser, which must outlive it (a recogniser serves one caller at a time, so each
// worker has its own).
class RecogniserProcessor final : public FrameProcessor {
 public:
  explicit RecogniserProcessor(Recogniser& recogniser) noexcept : recogniser_(&recogniser) {}
  Recognition process(const RecogniserFrame& frame, const Deadline& deadline,
                      const RecognitionLimits& limits) noexcept override {
    return recogniser_->recognise(frame, deadline, limits);
  }

 private:
  Recogniser* recogniser_;
};

}  // namespace lfr::recog
