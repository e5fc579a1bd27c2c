#pragma once
// The two-stage classifier: the class (and a coarse yaw) of an object image, by the improved
// pre-stage and SIFT verification together.
//
//   1. pre-stage: the image's colour histogram against every training view
//      (HistogramPrestage): the best `candidates` classes, each with its best view's yaw.
//   2. main stage: trimmed SIFT on the image (the strongest `keypoints`, optionally only on a
//      mask), matched against the candidates' descriptors only (DescriptorDatabase::match, or
//      match_within a yaw window around each candidate's coarse yaw), Lowe's ratio across
//      classes.
//   3. verification: pose clusters and affine fits (PoseClusters). The best verified
//      hypothesis decides the class; its yaw is its view's, moved towards the neighbouring
//      training view of the same class in proportion to the inliers that view verified.
//   4. fallback, when nothing verifies: the candidate with clearly more ratio-test matches
//      than the pre-stage's first (choose_by_votes), else the pre-stage's first.
//
// Everything is sized at create(); classify() allocates nothing. One caller at a time (the
// pre-stage and the database are used with their scratch). The pre-stage, the database and
// the clock must outlive the classifier.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "lfr/platform/clock.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/named_enum.hpp"
#include "lfr/recog/error.hpp"
#include "lfr/recog/match/descriptor_database.hpp"
#include "lfr/recog/match/pose_clusters.hpp"
#include "lfr/recog/match/vote_fallback.hpp"
#include "lfr/recog/prestage/colour_histogram.hpp"
#include "lfr/recog/prestage/histogram_prestage.hpp"
#include "lfr/recog/sift/sift.hpp"

namespace lfr::recog {

// Verified hypotheses kept per image (the best decides; the others refine its yaw).
inline constexpr std::size_t kMaxTwoStageHypotheses = 16;

struct TwoStageConfig {
  std::uint32_t max_width = 128;  // the largest image
  std::uint32_t max_height = 128;
  std::size_t candidates = 10;   // classes the pre-stage passes on (1 .. kMaxFallbackCandidates)
  float ratio = 0.9f;            // Lowe's d1/d2, (0, 1]
  std::size_t keypoints = 2000;  // the query's SIFT budget: the strongest kept; also the
                                 // most matches verified
  SiftOptions sift{};            // the query's (real time: no upsampled octave)
  PoseClusterOptions clusters{};
  std::size_t max_clusters = 64;  // bins verified per image, largest first
  // Each candidate searched only among its views within +-yaw_window_deg of its coarse yaw;
  // >= 180: every view of each candidate.
  std::uint16_t yaw_window_deg = 360;
  std::size_t vote_margin = 3;  // unverified: matches a candidate needs over the first's
  // The yaw between neighbouring training views of a class (e.g. 90 for views every 90
  // degrees), which the yaw estimate interpolates between; 0: the best view's yaw.
  std::uint16_t view_spacing_deg = 0;
};

// A caller-owned RGB8 image; `stride` in bytes per row (>= 3 * width).
struct RgbView {
  const std::uint8_t* data = nullptr;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::size_t stride = 0;
};

#define LFR_RECOG_TWO_STAGE_DECISIONS(X)                                                   \
  X(verified, "a pose cluster of a candidate class passed geometric verification")         \
  X(fallback, "nothing verified: the candidate with clearly most matches, else the first") \
  X(none, "the pre-stage gave no candidate")
LFR_DECLARE_NAMED_ENUM(TwoStageDecision, std::uint8_t, LFR_RECOG_TWO_STAGE_DECISIONS);

// Milliseconds per stage; total is their sum.
struct TwoStageTimes {
  double histogram = 0.0;  // 0 when the caller gave the histogram
  double prestage = 0.0;
  double sift = 0.0;
  double match = 0.0;
  double verify = 0.0;  // pose clusters, the fallback and the yaw estimate
  double total = 0.0;
};

// Valid until the next classify(): the spans point into the classifier's buffers.
struct TwoStageResult {
  TwoStageDecision decision = TwoStageDecision::none;
  std::uint16_t class_id = 0;                  // when decision != none
  std::uint16_t yaw = 0;                       // degrees, [0, 360): the estimated pose
  std::span<const Candidate> candidates;       // the pre-stage's, best first
  std::span<const PoseHypothesis> hypotheses;  // verified, most inliers first
  std::size_t keypoints = 0;                   // the query's SIFT keypoints
  std::size_t matches = 0;                     // ratio-test matches against the candidates
  TwoStageTimes ms;
};

// The yaw of the best of `found` (verified hypotheses, most inliers first, not empty): its
// view's, moved towards a neighbouring training view of the same class (view_spacing_deg
// away) in proportion to the inliers that view verified; 0 spacing: the view's yaw.
[[nodiscard]] std::uint16_t estimated_yaw(std::span<const PoseHypothesis> found,
                                          const DescriptorDatabase& database,
                                          std::uint16_t view_spacing_deg) noexcept;

class TwoStageClassifier {
 public:
  // invalid_input for zero sizes, candidates outside 1 .. kMaxFallbackCandidates, a ratio
  // outside (0, 1], no keypoints, no clusters, a view spacing over 180 degrees, or SIFT or
  // cluster options that their own create() refuses.
  static expected<TwoStageClassifier, Error> create(const TwoStageConfig& config,
                                                    HistogramPrestage& prestage,
                                                    DescriptorDatabase& database,
                                                    const Clock& clock);

  // The image's class: its colour histogram and grey levels (BT.601 weights, rounded as
  // OpenCV 4's cvtColor) are taken here. `mask`, when given, has the image's size: keypoints
  // only where it is non-zero (the object's pixels). invalid_input for an image with no
  // pixels, larger than the configured size, a stride too short or a mask of another size.
  // Allocates nothing.
  expected<TwoStageResult, Error> classify(RgbView image,
                                           GreyView<std::uint8_t> mask = {}) noexcept;
  // As above, for a caller that has the pre-stage's feature already (taken at load, or from
  // another crop) and the image in grey.
  expected<TwoStageResult, Error> classify(const ColourHistogram& histogram,
                                           GreyView<std::uint8_t> grey,
                                           GreyView<std::uint8_t> mask = {}) noexcept;

  // The last query's SIFT features, for a caller that also matches them otherwise (e.g.
  // against every class, for comparison). Valid until the next classify().
  [[nodiscard]] std::span<const Keypoint> query_keypoints() const noexcept {
    return sift_.keypoints().first(keypoints_);
  }
  [[nodiscard]] std::span<const Descriptor> query_descriptors() const noexcept {
    return sift_.descriptors().first(keypoints_);
  }
  // The last query's ratio-test matches against the candidates.
  [[nodiscard]] std::span<const Match> matches() const noexcept {
    return std::span(matches_).first(matched_);
  }

  [[nodiscard]] const TwoStageConfig& config() const noexcept { return config_; }

 private:
  TwoStageClassifier(const TwoStageConfig& config, HistogramPrestage& prestage,
                     DescriptorDatabase& database, const Clock& clock, Sift sift,
                     PoseClusters clusters);
  [[nodiscard]] double ms_since(Timestamp t0) const noexcept;
  expected<TwoStageResult, Error> run(const ColourHistogram& histogram, GreyView<std::uint8_t> grey,
                                      GreyView<std::uint8_t> mask,
                                      const TwoStageTimes& before) noexcept;

  TwoStageConfig config_;
  HistogramPrestage* prestage_;
  DescriptorDatabase* database_;
  const Clock* clock_;
  Sift sift_;
  PoseClusters clusters_;
  ColourHistogram histogram_;          // classify(RgbView)'s
  std::vector<std::uint8_t> grey_;     // classify(RgbView)'s, max_width * max_height
  std::vector<Candidate> candidates_;  // config.candidates
  std::vector<std::uint16_t> classes_;
  std::vector<ClassWindow> windows_;
  std::vector<Match> matches_;  // config.keypoints
  std::array<PoseHypothesis, kMaxTwoStageHypotheses> hypotheses_{};
  std::size_t keypoints_ = 0;  // of the last query
  std::size_t matched_ = 0;    // of matches_, from the last query
};

}  // namespace lfr::recog
