#include "lfr/recog/pose/pose_refiner.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace lfr::recog {
namespace {

constexpr float kDegree = std::numbers::pi_v<float> / 180.0f;

glm::mat3 axis_rotation(const glm::vec3& axis, float angle) noexcept {
  return glm::mat3(glm::rotate(glm::mat4(1.0f), angle, axis));
}

struct Steps {
  float rotation;  // radians
  float lateral;   // pixels
  float depth;     // share of z
};

// The twelve neighbours of `pose` at `steps`: +-rotation about the camera's x, y, z through
// the object's centre, then +-translation along x, y (lateral pixels at the centre's depth)
// and z.
void neighbours(const lf::Pose& pose, const glm::vec3& centre, const lf::Intrinsics& k,
                const Steps& s, std::array<lf::Pose, 12>& out) noexcept {
  const glm::vec3 c = pose.rotation * centre + pose.translation;
  const float z = std::max(c.z, 1e-3f);
  const glm::vec3 move(s.lateral * z / k.fx, s.lateral * z / k.fy, s.depth * z);
  for (std::size_t a = 0; a < 3; ++a) {
    const auto axis = static_cast<glm::length_t>(a);
    glm::vec3 unit(0.0f);
    unit[axis] = 1.0f;
    out[2 * a] = rotate_about(pose, unit, s.rotation, c);
    out[2 * a + 1] = rotate_about(pose, unit, -s.rotation, c);
    lf::Pose plus = pose;
    lf::Pose minus = pose;
    plus.translation[axis] += move[axis];
    minus.translation[axis] -= move[axis];
    out[6 + 2 * a] = plus;
    out[7 + 2 * a] = minus;
  }
}

bool converged(const Steps& s, const RefineOptions& o) noexcept {
  return s.rotation < o.min_rotation_step_deg * kDegree && s.lateral < o.min_lateral_step_px &&
         s.depth < o.min_depth_step;
}

}  // namespace

LFR_DEFINE_NAMED_ENUM(RefineStop, LFR_RECOG_REFINE_STOPS)

double candidate_score(const lf::Dissimilarity& d, const lf::SimilarityWeights& weights,
                       float depth_truncation_m) noexcept {
  return d.robust_score(weights, depth_truncation_m);
}

lf::Pose rotate_about(const lf::Pose& pose, const glm::vec3& axis, float angle_rad,
                      const glm::vec3& centre_cam) noexcept {
  const glm::mat3 d = axis_rotation(axis, angle_rad);
  lf::Pose out;
  out.rotation = d * pose.rotation;
  out.translation = d * (pose.translation - centre_cam) + centre_cam;
  return out;
}

RefineResult PoseRefiner::refine(ViewSynthesiser& synthesiser, const lf::Intrinsics& k,
                                 const lf::ObservedImage& observed, const lf::Pose& initial,
                                 const glm::vec3& centre, const RefineOptions& options,
                                 const Clock& clock, const Deadline& deadline,
                                 double initial_score) noexcept {
  RefineResult r;
  r.pose = initial;
  if (initial_score < 0.0) {
    std::array<lf::Dissimilarity, 1> first{};
    if (!synthesiser.compare(k, std::span(&initial, 1), observed, first)) {
      r.stop = RefineStop::failed;
      r.score = INFINITY;
      r.initial_score = INFINITY;
      return r;
    }
    initial_score = candidate_score(first[0], options.weights, observed.depth_truncation_m);
    r.evaluations = 1;
  }
  r.score = initial_score;
  r.initial_score = initial_score;
  Steps steps{options.rotation_step_deg * kDegree, options.lateral_step_px, options.depth_step};
  const std::size_t batch = std::min(kCandidates, synthesiser.max_batch());
  Duration batch_cost = Duration::zero();
  for (;;) {
    if (options.good_enough > 0.0 && r.score <= options.good_enough) {
      r.stop = RefineStop::good_enough;
      return r;
    }
    if (converged(steps, options)) {
      r.stop = RefineStop::converged;
      return r;
    }
    if (r.iterations >= options.max_iterations) {
      r.stop = RefineStop::iterations;
      return r;
    }
    if (!deadline.allows(clock, batch_cost)) {
      r.stop = RefineStop::deadline;
      return r;
    }
    const Timestamp t0 = clock.now();
    neighbours(r.pose, centre, k, steps, poses_);
    for (std::size_t first = 0; first < kCandidates; first += batch) {
      const std::size_t n = std::min(batch, kCandidates - first);
      if (!synthesiser.compare(k, std::span(poses_).subspan(first, n), observed,
                               std::span(scores_).subspan(first, n))) {
        r.stop = RefineStop::failed;
        return r;
      }
    }
    batch_cost = clock.now() - t0;
    ++r.iterations;
    r.evaluations += static_cast<std::uint32_t>(kCandidates);
    std::size_t best = kCandidates;
    double best_score = r.score;
    for (std::size_t i = 0; i < kCandidates; ++i) {
      const double s = candidate_score(scores_[i], options.weights, observed.depth_truncation_m);
      if (s < best_score) {
        best_score = s;
        best = i;
      }
    }
    if (best == kCandidates) {
      steps = {steps.rotation * 0.5f, steps.lateral * 0.5f, steps.depth * 0.5f};
    } else {
      r.pose = poses_[best];
      r.score = best_score;
    }
  }
}

}  // namespace lfr::recog
