#pragma once
// The recogniser: class and 6-DoF pose of an object in a camera frame, by the paper's
// analysis by synthesis (section 3, Fig. 5), anytime against the frame's deadline.
//
//   1. find the object: the ROI when the caller gives one (a detector's box); else, with
//      depth, the near foreground (depths within the largest object's diameter of the
//      nearest); else the whole frame. With depth, the foreground also masks what follows;
//      without, a ROI's pixels whose colours its surroundings lack do (`colour_mask`).
//   2. pre-stage: the colour histogram of the object's pixels against every training view
//      (Bhattacharyya): the best `candidates` classes, and per class its best views.
//   3. main stage: SIFT on the crop, matched against the candidate classes only (Lowe's ratio
//      across classes), the matches' 3D points into PnP + RANSAC: a pose when enough agree.
//   4. initial poses: every view of the candidate classes at `rolls` in-plane angles, ranked
//      by a 20x20 template of each (grey levels, silhouette) against the ROI; the best
//      placed where the ROI says (the silhouette's box fitted to it, the depth from the
//      frame's where there is some), plus PnP's pose; with depth, each aligned to the
//      foreground's points (ICP on the object's surface), without depth but with a
//      silhouette, its outline aligned to the silhouette's boundary; with depth, the best
//      fit's twin besides (`flip_twins`: turned half round to show the object's other side);
//      rendered small and compared, the best kept.
//   5. refinement by synthesis (PoseRefiner): the best `starts` refined briefly at the
//      coarsest level, the best of them and its half-turned twins (`flip_twins`) likewise;
//      the winner coarse to fine over `levels` (the crop's larger side in pixels), until the
//      score stops improving or the deadline comes; then, in time, aligned once more (to the
//      points; or to the outline, kept where it compares no worse) and scored.
//
// Everything is sized at create(); recognise() allocates nothing. One caller at a time.
// The database and the synthesisers (one per database object, in its order) must outlive it,
// and serve it alone while it runs (matching uses the database's scratch): recognisers on
// several threads each need their own database copy and synthesisers.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/lf/render/view_comparison.hpp"
#include "lfr/lf/render/view_image.hpp"
#include "lfr/platform/clock.hpp"
#include "lfr/platform/deadline.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/named_enum.hpp"
#include "lfr/recog/database/object_database.hpp"
#include "lfr/recog/error.hpp"
#include "lfr/recog/match/descriptor_database.hpp"
#include "lfr/recog/pose/pnp.hpp"
#include "lfr/recog/pose/pose_refiner.hpp"
#include "lfr/recog/pose/view_synthesiser.hpp"
#include "lfr/recog/sift/sift.hpp"

namespace lfr::recog {

inline constexpr std::size_t kMaxRecogniserCandidates = 8;
inline constexpr std::size_t kMaxRecogniserLevels = 4;

struct RecogniserConfig {
  std::uint32_t max_width = 1280;  // the largest frame
  std::uint32_t max_height = 1024;
  std::uint32_t candidates = 3;  // classes the pre-stage passes on (1 .. 8)
  // Of those, only the classes whose pre-stage similarity is at least this share of the best
  // one's go on (0 .. 1; 0: all): a colour histogram that tells the classes apart clearly
  // (the object's own pixels, with depth) keeps the pose search from answering a class the
  // colours rule out.
  float prestage_gate = 0.0f;
  // (view, roll) pairs per class rendered as initial poses: those whose small templates
  // (grey levels and silhouette over the box) look most like the ROI (1 .. 64).
  std::uint32_t views_per_class = 16;
  std::uint32_t rolls = 12;       // in-plane angles tried per view (1 .. 72)
  std::uint32_t sift_size = 256;  // the crop's larger side for SIFT (0: no SIFT stage)
  std::uint32_t keypoints = 400;  // SIFT budget on the crop
  float ratio = 0.8f;             // Lowe's
  std::uint32_t min_pnp_inliers = 8;
  // A PnP pose with this many inliers is refined alone, the views' poses set aside.
  std::uint32_t trusted_pnp_inliers = 15;
  // Comparison sizes, coarse to fine: the crop's larger side, pixels; 0 ends the list.
  std::array<std::uint32_t, kMaxRecogniserLevels> levels{32, 64, 0, 0};
  std::uint32_t refine_iterations = 30;  // per level
  // Initial poses refined for start_iterations at the coarsest level before the best of them
  // goes on (1 .. 8): a guard against starting in a poor basin.
  std::uint32_t starts = 3;
  std::uint32_t start_iterations = 6;
  // With depth: each initial pose is first aligned to the foreground's points (point-to-plane
  // ICP against the object's surface, gathered at create() from the views the light field
  // renders) for this many steps; 0: not aligned.
  std::uint32_t align_iterations = 8;
  // Of the views_per_class aligned pairs, this many fitting best (observed points on the
  // surface, the surface's silhouette inside the foreground) are rendered (1 .. 64).
  std::uint32_t aligned_per_class = 8;
  // Neither depth nor a mask, but a ROI: the ROI's pixels whose colours are rare in a ring
  // around it are the object (its silhouette, for the pre-stage, SIFT and the comparisons).
  bool colour_mask = true;
  // With a silhouette and no depth: each initial pose's outline aligned to it first.
  bool contour_align = true;
  // The best start's twins, turned half round about the silhouette's two axes and about the
  // line of sight (what the silhouette cannot tell from it: the duck's, the banana's other
  // side), refined as the starts were; the best of them all goes on. With depth, also the
  // best-fitting initial pose's twin about the object's own axis most nearly across the line
  // of sight, compared with the initial poses (the duck from behind, taken for its front).
  bool flip_twins = true;
  float roi_margin = 0.2f;  // added around the ROI on each side, share of its size
  // How the candidate views are rendered: the synthesisers recog::Onboard makes for the
  // recogniser render this way (a caller that makes its own chooses theirs).
  lf::RenderMode render_mode = lf::RenderMode::fast;
  lf::SimilarityWeights weights{};
  // Which initial poses are tried (at least one) and whether they are refined: the variants
  // `lfr eval pose` compares (PnP alone, PnP + refinement, the views alone + refinement).
  bool pnp_init = true;
  bool view_init = true;
  bool refine = true;
};

struct Roi {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t width = 0;
  std::int32_t height = 0;
};

struct RecogniserFrame {
  lf::Intrinsics k;                    // its width and height are the frame's
  std::span<const std::uint8_t> rgb;   // RGB8, width * height * 3
  std::span<const float> depth;        // metres, 0 invalid; empty: none
  std::span<const std::uint8_t> mask;  // non-zero: object; empty: unknown
  std::optional<Roi> roi;              // the object's box, when a detector knows it
  int class_hint = -1;                 // a database class the object is known to be
};

#define LFR_RECOG_RECOGNITION_STATUSES(X)                                          \
  X(converged, "the refinement reached a minimum (or its iteration cap)")          \
  X(deadline, "the deadline came first: the best pose so far")                     \
  X(no_match, "nothing in the frame looked like any object of the database")       \
  X(invalid_input, "the frame was refused: sizes, intrinsics or ROI out of range") \
  X(classified, "the pre-stage's classes only: no pose was asked for")
LFR_DECLARE_NAMED_ENUM(RecognitionStatus, std::uint8_t, LFR_RECOG_RECOGNITION_STATUSES);

#define LFR_RECOG_POSE_INITS(X)                                                \
  X(none, "no initial pose")                                                   \
  X(views, "a database view, turned in the image plane and placed by the ROI") \
  X(pnp, "PnP + RANSAC on the SIFT matches' 3D points")
LFR_DECLARE_NAMED_ENUM(PoseInit, std::uint8_t, LFR_RECOG_POSE_INITS);

// What one frame may spend, beyond the configuration: how a scheduler degrades a frame that
// cannot have the whole recognition in time (recog::Pipeline, in this order).
struct RecognitionLimits {
  std::uint32_t refine_iterations = 0;  // per level, at most the configuration's; 0: those
  bool refine = true;                   // false: the best initial pose, unrefined
  bool pose = true;                     // false: the pre-stage's classes only (`classified`)
};

struct RecognitionCandidate {
  std::uint16_t class_id = 0;
  float prestage = 0.0f;  // the pre-stage's similarity, 0 .. 1
  double score = 0.0;     // the best initial pose's dissimilarity (lower is better)
};

// Milliseconds per stage.
struct RecognitionTimes {
  double find = 0.0;
  double prestage = 0.0;
  double sift = 0.0;  // extraction, matching and PnP
  double initialise = 0.0;
  double refine = 0.0;
  double total = 0.0;
};

struct Recognition {
  RecognitionStatus status = RecognitionStatus::no_match;
  std::uint16_t class_id = 0;
  lf::Pose pose;       // model to camera, metres
  double score = 0.0;  // robust dissimilarity at the finest level reached (lower is better)
  std::uint32_t iterations = 0;
  std::array<RecognitionCandidate, kMaxRecogniserCandidates> candidates{};
  std::size_t candidate_count = 0;
  PoseInit init = PoseInit::none;
  lf::Pose initial_pose;  // where refinement started
  std::uint32_t pnp_inliers = 0;
  Roi roi;  // where the object was looked for
  RecognitionTimes ms;
};

class Recogniser {
 public:
  // invalid_input for a configuration out of range, a synthesiser count that is not the
  // database's object count, or a synthesiser whose batches are too small.
  static expected<Recogniser, Error> create(const RecogniserConfig& config,
                                            ObjectDatabase& database,
                                            std::span<ViewSynthesiser* const> synthesisers,
                                            const Clock& clock);

  Recognition recognise(const RecogniserFrame& frame, const Deadline& deadline,
                        const RecognitionLimits& limits = {}) noexcept;

  // The dissimilarity recognise() would give `pose` of `class_id` on this frame at its finest
  // level (for evaluation: the score at the true pose); +infinity for a frame it refuses.
  [[nodiscard]] double score(const RecogniserFrame& frame, std::uint16_t class_id,
                             const lf::Pose& pose) noexcept;

  [[nodiscard]] const RecogniserConfig& config() const noexcept { return config_; }
  // Switches the initialisations and the refinement (config's pnp_init, view_init, refine)
  // between frames; invalid_input when neither initialisation is left.
  expected<void, Error> set_stages(bool pnp_init, bool view_init, bool refine) noexcept;

  Recogniser(Recogniser&&) noexcept;
  Recogniser& operator=(Recogniser&&) noexcept;
  ~Recogniser();

 private:
  struct State;
  explicit Recogniser(std::unique_ptr<State> state, const RecogniserConfig& config);
  std::unique_ptr<State> state_;
  RecogniserConfig config_;
};

}  // namespace lfr::recog
