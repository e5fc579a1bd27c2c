#pragma once
// Lowe's verification of descriptor matches (Lowe 2004, section 7): Hough voting for a
// coarse pose, then a least-squares affine fit per cluster with outlier rejection.
//
// Voting. A match between a query keypoint and a training keypoint implies a similarity
// (scale ratio, rotation, translation); through it the training view's centre lands at a
// predicted position in the query. Each match votes in (training view, log2 scale ratio in
// bins of one octave, rotation in bins of 30 degrees, predicted x and y in bins of 0.25 of the
// training view's larger side times the scale bin's centre scale), for the two closest bins
// in each dimension: 16 votes. Tying the location bin width to the scale bin keeps one grid
// per scale bin, so two matches that agree fall into the same bins (a width taken from each
// match's own scale would not). The training view's size comes from the database (its
// ViewExtent, else its keypoints' bounding box).
//
// Verification. Bins with >= min_cluster votes, largest first, are fitted with an affine
// transform from training to query coordinates (normal equations in double, on centred
// points). Matches whose residual exceeds max(residual_px, residual_fraction x the projected
// view size), or whose keypoint scale or rotation disagrees with the fit, are dropped and the
// fit is redone until none is. Matches of the same view outside the bin that agree with the
// fit are then added (Lowe's top-down step) and the fit redone once more. A fit is rejected
// for too few inliers, a mirror image (det <= 0), a scale outside [min_scale, max_scale] or
// a shear beyond max_anisotropy (ratio of singular values). An accepted hypothesis claims its
// inliers: later clusters (a neighbouring bin of the same object) see only what is left.
//
// Three matches determine an affine transform exactly, so a 3-inlier hypothesis is weak
// evidence; the consistency of each match's own scale and rotation with the fit is what makes
// chance triples rare. Callers that need more certainty raise min_inliers or use the score.
//
// All storage is sized at create(); verify() allocates nothing. One caller at a time.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "lfr/platform/expected.hpp"
#include "lfr/recog/error.hpp"
#include "lfr/recog/match/descriptor_database.hpp"
#include "lfr/recog/sift/sift.hpp"

namespace lfr::recog {

struct PoseClusterOptions {
  std::uint32_t min_cluster = 3;         // votes a bin needs to be verified
  std::uint32_t min_inliers = 3;         // inliers a fit needs to be accepted
  float location_bin_fraction = 0.25f;   // of the projected training view's larger side
  float residual_px = 2.0f;              // an inlier's residual may always be this large
  float residual_fraction = 0.05f;       // ... or this fraction of the projected view size
  float max_angle_error_deg = 20.0f;     // keypoint rotation against the fit's
  float max_scale_error_octaves = 0.6f;  // keypoint scale ratio against the fit's, |log2|
  float min_scale = 1.0f / 32.0f;        // plausible singular values of the fit
  float max_scale = 32.0f;
  float max_anisotropy = 4.0f;  // largest over smallest singular value
  int max_iterations = 16;      // of fit and reject
  bool top_down = true;         // add agreeing matches of the same view outside the bin
};

struct PoseClusterCapacity {
  std::size_t max_matches = 2048;  // per verify() call
  std::size_t max_clusters = 64;   // bins verified per call, largest first
};

// The similarity nearest to an affine transform: x' = scale R(angle) x + t.
struct Similarity {
  float scale = 1.0f;
  float angle = 0.0f;  // radians, (-pi, pi], from +x towards +y like keypoint orientations
  float tx = 0.0f;
  float ty = 0.0f;
};

// Training view coordinates to query coordinates: x' = a[0] x + a[1] y + a[2],
// y' = a[3] x + a[4] y + a[5].
using Affine = std::array<float, 6>;

[[nodiscard]] Similarity nearest_similarity(const Affine& a) noexcept;

struct PoseHypothesis {
  std::uint16_t class_id = 0;
  std::uint16_t view_id = 0;
  std::uint32_t view = 0;  // the database's view index
  Affine affine{};
  std::uint32_t inliers = 0;
  float score = 0.0f;              // sum over inliers of 1 - d1/d2 (distinctive matches weigh more)
  float rms_residual = 0.0f;       // query pixels
  std::uint32_t votes = 0;         // of the bin it came from
  std::uint32_t first_inlier = 0;  // into PoseClusters::inliers()

  [[nodiscard]] Similarity similarity() const noexcept { return nearest_similarity(affine); }
};

class PoseClusters {
 public:
  // Fails for zero capacities, min_cluster or min_inliers below 3, or nonsense options.
  static expected<PoseClusters, Error> create(const PoseClusterOptions& options = {},
                                              const PoseClusterCapacity& capacity = {});

  // Verifies `matches` (query indices into `query`, entries of `database`) and writes the
  // accepted hypotheses, most inliers first, at most out.size(); returns how many.
  // capacity_exceeded for more than max_matches matches; invalid_input for an index out of
  // range. Allocates nothing.
  expected<std::size_t, Error> verify(std::span<const Keypoint> query,
                                      std::span<const Match> matches,
                                      const DescriptorDatabase& database,
                                      std::span<PoseHypothesis> out) noexcept;

  // A hypothesis's inliers: indices into the `matches` given to the last verify(). Valid
  // until the next call.
  [[nodiscard]] std::span<const std::uint32_t> inliers(const PoseHypothesis& h) const noexcept {
    return {inliers_.data() + h.first_inlier, h.inliers};
  }

  [[nodiscard]] const PoseClusterOptions& options() const noexcept { return options_; }

 private:
  struct BinKey {
    std::uint32_t view;
    std::int16_t x;
    std::int16_t y;
    std::int8_t scale;
    std::uint8_t angle;
    friend bool operator==(const BinKey&, const BinKey&) = default;
  };
  struct Slot {
    BinKey key;
    std::uint32_t votes;  // 0: empty
    std::uint32_t bin;    // ordinal among the used slots
  };
  // A match's implied similarity and its training and query positions.
  struct Pose {
    float log2_scale;
    float angle;  // radians, [0, 2pi)
    float tx;     // training keypoint position
    float ty;
    float qx;  // query keypoint position
    float qy;
  };
  struct Fit;

  PoseClusters(const PoseClusterOptions& options, const PoseClusterCapacity& capacity);
  std::uint32_t insert(const BinKey& key) noexcept;
  bool fit(std::span<const std::uint32_t> members, Fit& out) const noexcept;
  bool agrees(std::uint32_t match, const Fit& f, float threshold) const noexcept;
  std::size_t refine(std::size_t count, Fit& f, float view_size) noexcept;
  // verify()'s three steps: the votes cast, the bins ordered, the candidates verified.
  std::size_t cast_votes(std::span<const Keypoint> query, std::span<const Match> matches,
                         const DescriptorDatabase& database) noexcept;
  std::size_t order_bins(std::size_t votes) noexcept;
  std::size_t verify_bins(std::size_t candidate_count, std::size_t matches,
                          const DescriptorDatabase& database,
                          std::span<PoseHypothesis> out) noexcept;
  [[nodiscard]] std::uint32_t bin_votes(std::uint32_t bin) const noexcept {
    return bin_offset_[bin + 1] - bin_offset_[bin];
  }

  PoseClusterOptions options_;
  PoseClusterCapacity capacity_;
  std::vector<Slot> table_;          // open addressing, a power of two, at most half full
  std::vector<std::uint32_t> used_;  // slot of each bin, in order of first vote
  std::size_t bin_count_ = 0;
  std::vector<std::uint32_t> vote_bin_;    // per vote
  std::vector<std::uint32_t> vote_match_;  // per vote
  std::vector<std::uint32_t> bin_offset_;  // per bin + 1: its members in members_
  std::vector<std::uint32_t> members_;
  std::vector<std::uint32_t> candidates_;  // bins worth verifying
  std::vector<Pose> pose_;                 // per match
  std::vector<std::uint32_t> match_view_;  // per match
  std::vector<std::uint8_t> state_;        // per match: free, in the current fit, claimed
  std::vector<std::uint32_t> work_;        // the current fit's matches
  std::vector<std::uint32_t> inliers_;     // every accepted hypothesis's, one after another
  std::vector<float> weight_;              // per match, 1 - d1/d2
  std::size_t inlier_count_ = 0;
};

}  // namespace lfr::recog
