#pragma once
// A pose from 2D-3D correspondences with outliers: the initialiser of the 6-DoF stage, run
// on the matches of a verified hypothesis (model points with known 3D position, seen at
// query keypoints).
//
// RANSAC over minimal samples of four: P3P (Grunert's quartic, in doubles) on three points
// gives up to four poses, the fourth point picks one and must itself reproject within
// inlier_px, else the sample is dropped before the (costlier) scoring of every point.
// Hypotheses are scored by inlier count, ties broken by the lower summed squared error. A
// point that lands behind the camera (z <= 0) is never an inlier: its projection through the
// centre can fall near its keypoint by chance, and a pose that explains points that way is
// a mirror image. The iteration count adapts to the best inlier ratio seen so far, for the
// given confidence that one sample was all inliers. The winner is refined by
// Levenberg-Marquardt on its inliers, the inliers recounted with the refined pose, and the
// two repeated once if the set grew.
//
// Conventions (DESIGN.md): camera frame x right, y down, z forward; the pose maps model to
// camera, x_cam = R x_model + t, metres; pinhole intrinsics, no distortion.
//
// All storage is sized at create(); solve() allocates nothing and, for a given seed and
// input, always gives the same answer (its random generator restarts from the seed on every
// call). One caller at a time.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/recog/error.hpp"

namespace lfr::recog {

struct PnpOptions {
  float inlier_px = 4.0f;     // reprojection error threshold for inliers, pixels
  float confidence = 0.999f;  // RANSAC stops when it is this sure it has seen an all-inlier sample
  std::uint32_t max_iterations = 1000;   // samples drawn at most
  std::uint32_t min_inliers = 6;         // fewer: no_match
  std::uint32_t refine_iterations = 10;  // Levenberg-Marquardt steps on the inliers (0: none)
  std::uint32_t seed = 1;                // same seed and input, same answer
};

struct PnpResult {
  lf::Pose pose;
  std::uint32_t inliers = 0;
  float rms_px = 0.0f;           // reprojection error over the inliers
  std::uint32_t iterations = 0;  // RANSAC samples drawn
};

class PnpRansac {
 public:
  // capacity: the most correspondences one solve() may be given (1 to 2^24). Fails for a
  // zero capacity, a threshold that is not positive and finite, confidence outside (0, 1),
  // no iterations, or min_inliers below 4.
  static expected<PnpRansac, Error> create(std::size_t capacity, const PnpOptions& options = {});

  // object[i] (model frame, metres) is seen at image[i] (pixels). invalid_input for spans of
  // different sizes, fewer than 4 correspondences, intrinsics that are not valid() or not
  // finite, or a value that is not finite; capacity_exceeded for more than capacity();
  // no_match when no hypothesis reaches min_inliers, which includes a degenerate
  // configuration (all points collinear or coincident, in the model or in the image).
  // Allocates nothing.
  expected<PnpResult, Error> solve(std::span<const glm::vec3> object,
                                   std::span<const glm::vec2> image,
                                   const lf::Intrinsics& k) noexcept;

  // Per correspondence of the last successful solve(): 1 for an inlier of the returned pose,
  // else 0. Empty after a failed one. Valid until the next call.
  [[nodiscard]] std::span<const std::uint8_t> inliers() const noexcept {
    return {mask_.data(), mask_count_};
  }

  [[nodiscard]] std::size_t capacity() const noexcept { return mask_.size(); }
  [[nodiscard]] const PnpOptions& options() const noexcept { return options_; }

 private:
  struct Score {
    std::uint32_t inliers = 0;
    double error = 0.0;  // summed squared pixel error of the inliers
  };
  struct Problem;

  PnpRansac(std::size_t capacity, const PnpOptions& options);
  bool hypothesis(const Problem& p, const std::uint32_t (&sample)[4], lf::Pose& out) const noexcept;
  Score score(const Problem& p, const lf::Pose& pose, std::uint32_t to_beat) const noexcept;
  std::uint32_t mark_inliers(const Problem& p, const lf::Pose& pose) noexcept;
  lf::Pose refine(const Problem& p, const lf::Pose& pose, std::uint32_t& inliers) noexcept;

  PnpOptions options_;
  std::vector<std::uint8_t> mask_;        // per correspondence
  std::size_t mask_count_ = 0;            // correspondences of the last solve
  std::vector<glm::vec3> inlier_object_;  // the current inliers, gathered for refinement
  std::vector<glm::vec2> inlier_image_;
};

// Levenberg-Marquardt on the reprojection error of all given correspondences, from
// `initial`, at most `iterations` steps (fewer once a step no longer helps). The rotation
// moves through the exponential map, so it stays a rotation. Points at z <= 0 under the
// current pose are left out of a step. Returns `initial` for spans of different sizes, fewer
// than 3 correspondences or invalid intrinsics. Allocates nothing.
[[nodiscard]] lf::Pose refine_pose(const lf::Pose& initial, std::span<const glm::vec3> object,
                                   std::span<const glm::vec2> image, const lf::Intrinsics& k,
                                   std::uint32_t iterations) noexcept;

}  // namespace lfr::recog
