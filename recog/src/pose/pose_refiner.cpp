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

// `pose` moved by t[j] steps along each of the six directions: turns about the camera's x, y
// and z through the object's centre, then translations across the image along x and y
// (lateral pixels at the centre's depth) and along the centre's line of sight (a share of its
// distance). The last is what a depth step must be: along the camera's z, an object off the
// optical axis would also slide across the image (by the step's share of its offset from the
// principal point, tens of pixels at a frame's edge), so a step that fixes its size would
// spoil its place and be refused; along the line of sight only its size changes.
lf::Pose moved(const lf::Pose& pose, const glm::vec3& centre, const lf::Intrinsics& k,
               const Steps& s, const std::array<float, 6>& t) noexcept {
  const glm::vec3 c = pose.rotation * centre + pose.translation;
  const float z = std::max(c.z, 1e-3f);
  lf::Pose out = pose;
  for (std::size_t a = 0; a < 3; ++a) {
    if (t[a] != 0.0f) {
      glm::vec3 unit(0.0f);
      unit[static_cast<glm::length_t>(a)] = 1.0f;
      out = rotate_about(out, unit, t[a] * s.rotation, c);  // c stays where it is
    }
  }
  out.translation += glm::vec3(t[3] * s.lateral * z / k.fx, t[4] * s.lateral * z / k.fy, 0.0f) +
                     t[5] * s.depth * c;
  return out;
}

// The twelve neighbours of `pose` at `steps`: one step either way along each direction,
// + then - (moved()'s order).
void neighbours(const lf::Pose& pose, const glm::vec3& centre, const lf::Intrinsics& k,
                const Steps& s, std::span<lf::Pose, 12> out) noexcept {
  for (std::size_t j = 0; j < 6; ++j) {
    std::array<float, 6> t{};
    t[j] = 1.0f;
    out[2 * j] = moved(pose, centre, k, s, t);
    t[j] = -1.0f;
    out[2 * j + 1] = moved(pose, centre, k, s, t);
  }
}

// The move that the neighbours' scores point to, in steps per direction: where a direction's
// three scores (minus, here, plus) bend upwards, to the vertex of their parabola (at most two
// steps); else a step towards the lower neighbour if that is lower than here. Together these
// move along every direction at once, down a valley that runs oblique to all of them (a
// slightly turned object that also stands a little too far off: each step alone makes
// either worse, both together make it better), where steps one direction at a time stall.
std::array<float, 6> downhill(std::span<const double, 12> scores, double here) noexcept {
  std::array<float, 6> t{};
  for (std::size_t j = 0; j < 6; ++j) {
    const double plus = scores[2 * j];
    const double minus = scores[2 * j + 1];
    const double bend = plus + minus - 2.0 * here;
    if (std::isfinite(bend) && bend > 0.0) {
      t[j] = static_cast<float>(std::clamp((minus - plus) / (2.0 * bend), -2.0, 2.0));
    } else if (plus < here && !(minus < plus)) {
      t[j] = 1.0f;
    } else if (minus < here) {
      t[j] = -1.0f;
    }
  }
  return t;
}

// Every pose compared, `batch` at a time.
bool compare_all(ViewSynthesiser& synthesiser, const lf::Intrinsics& k,
                 const lf::ObservedImage& observed, std::span<const lf::Pose> poses,
                 std::span<lf::Dissimilarity> out, std::size_t batch) noexcept {
  for (std::size_t first = 0; first < poses.size(); first += batch) {
    const std::size_t n = std::min(batch, poses.size() - first);
    if (!synthesiser.compare(k, poses.subspan(first, n), observed, out.subspan(first, n))) {
      return false;
    }
  }
  return true;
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
  // The first batch's cost from the last call's (scaled by the view's pixels: the levels
  // differ four-fold), so that a call begun just before the deadline does not start one.
  const std::size_t pixels = k.pixels();
  Duration batch_cost = last_pixels_ > 0 ? last_batch_cost_ * static_cast<std::int64_t>(pixels) /
                                               static_cast<std::int64_t>(last_pixels_)
                                         : Duration::zero();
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
    neighbours(r.pose, centre, k, steps, std::span(poses_).first<kNeighbours>());
    if (!compare_all(synthesiser, k, observed, std::span(poses_).first(kNeighbours),
                     std::span(scores_).first(kNeighbours), batch)) {
      r.stop = RefineStop::failed;
      return r;
    }
    std::array<double, kNeighbours> s{};
    for (std::size_t i = 0; i < kNeighbours; ++i) {
      s[i] = candidate_score(scores_[i], options.weights, observed.depth_truncation_m);
    }
    // The joint move as the last candidate (none when no direction goes down).
    const std::array<float, 6> t = downhill(s, r.score);
    std::size_t candidates = kNeighbours;
    if (std::any_of(t.begin(), t.end(), [](float x) { return x != 0.0f; })) {
      poses_[kNeighbours] = moved(r.pose, centre, k, steps, t);
      if (!compare_all(synthesiser, k, observed, std::span(poses_).subspan(kNeighbours, 1),
                       std::span(scores_).subspan(kNeighbours, 1), batch)) {
        r.stop = RefineStop::failed;
        return r;
      }
      candidates = kCandidates;
    }
    batch_cost = clock.now() - t0;
    last_batch_cost_ = batch_cost;
    last_pixels_ = pixels;
    ++r.iterations;
    r.evaluations += static_cast<std::uint32_t>(candidates);
    std::size_t best = kCandidates;
    double best_score = r.score;
    for (std::size_t i = 0; i < candidates; ++i) {
      const double score = i < kNeighbours ? s[i]
                                           : candidate_score(scores_[i], options.weights,
                                                             observed.depth_truncation_m);
      if (score < best_score) {
        best_score = score;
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
