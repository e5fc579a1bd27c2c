#pragma once
// Refinement by synthesis (paper, section 3; Fig. 5's loop): from an initial pose, candidate
// poses around it are rendered and compared with the observed image, and the search moves
// to the best, until the comparison is good enough, stops improving or the frame's deadline
// comes. A compass (pattern) search over the six parameters: each step tries +-s along every
// direction (rotations about the camera's axes through the object's centre, translations
// across the image and along the centre's line of sight), all twelve in one batch of
// render_and_compare, then the joint move those twelve scores point to (per direction the
// vertex of the parabola through its three scores: a diagonal Newton step, which follows a
// valley oblique to every axis, where one axis at a time stalls); it moves to the best
// candidate that improves the score and otherwise halves the step sizes. It needs no
// gradients (a rendered light field's score is piecewise constant at pixel level) and its
// batches are what a GPU renders fastest; it converges to the local minimum it starts in,
// which is why the recogniser starts it from the best of many coarse candidates.
//
// Anytime: before each batch it asks the deadline whether one more batch (timed as the last
// one took: in this call, or for its first batch the previous call's, scaled by the view's
// pixels) still fits, and it always returns the best pose seen, never a worse one than the
// initial. Allocates nothing.

#include <array>
#include <cstdint>
#include <span>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/render/view_comparison.hpp"
#include "lfr/platform/clock.hpp"
#include "lfr/platform/deadline.hpp"
#include "lfr/platform/named_enum.hpp"
#include "lfr/recog/pose/view_synthesiser.hpp"

namespace lfr::recog {

#define LFR_RECOG_REFINE_STOPS(X)                                       \
  X(converged, "the steps shrank below their minimum: a local minimum") \
  X(good_enough, "the score reached the level asked for")               \
  X(deadline, "the frame's deadline left no time for another batch")    \
  X(iterations, "the iteration cap was reached")                        \
  X(failed, "the synthesiser refused a batch; the best pose so far is kept")
LFR_DECLARE_NAMED_ENUM(RefineStop, std::uint8_t, LFR_RECOG_REFINE_STOPS);

struct RefineOptions {
  float rotation_step_deg = 6.0f;      // the first step about each axis
  float lateral_step_px = 3.0f;        // the first step across the image, in k's pixels
  float depth_step = 0.04f;            // the first step along the optical axis, share of z
  float min_rotation_step_deg = 0.3f;  // below these (all three) it has converged
  float min_lateral_step_px = 0.25f;
  float min_depth_step = 0.002f;
  std::uint32_t max_iterations = 40;  // batches, the initial evaluation not counted
  double good_enough = 0.0;           // stop once the score is at or below this (0: never)
  lf::SimilarityWeights weights{};
};

struct RefineResult {
  lf::Pose pose;
  double score = 0.0;          // of pose
  double initial_score = 0.0;  // of the initial pose
  std::uint32_t iterations = 0;
  std::uint32_t evaluations = 0;  // poses rendered and compared
  RefineStop stop = RefineStop::converged;
};

// The scores the recogniser ranks candidates by: lf::Dissimilarity::robust_score, with the
// depth truncation the sums were taken with (the observed image's).
[[nodiscard]] double candidate_score(const lf::Dissimilarity& d,
                                     const lf::SimilarityWeights& weights,
                                     float depth_truncation_m) noexcept;

// The pose turned by `angle_rad` about the camera-frame `axis` (unit) through `centre_cam`
// (the object's centre in the camera frame): R' = dR R, t' = dR (t - c) + c.
[[nodiscard]] lf::Pose rotate_about(const lf::Pose& pose, const glm::vec3& axis, float angle_rad,
                                    const glm::vec3& centre_cam) noexcept;

class PoseRefiner {
 public:
  // `centre`: the object's centre in the model frame (rotations turn about it).
  // `initial_score`: the initial pose's score when the caller already has it (< 0: evaluate).
  RefineResult refine(ViewSynthesiser& synthesiser, const lf::Intrinsics& k,
                      const lf::ObservedImage& observed, const lf::Pose& initial,
                      const glm::vec3& centre, const RefineOptions& options, const Clock& clock,
                      const Deadline& deadline, double initial_score = -1.0) noexcept;

 private:
  // The twelve neighbours, then the joint move they point to.
  static constexpr std::size_t kNeighbours = 12;
  static constexpr std::size_t kCandidates = kNeighbours + 1;
  std::array<lf::Pose, kCandidates> poses_{};
  Duration last_batch_cost_ = Duration::zero();  // the last batch's, whichever call ran it
  std::size_t last_pixels_ = 0;                  // of the view it was rendered at
  std::array<lf::Dissimilarity, kCandidates> scores_{};
};

}  // namespace lfr::recog
