#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "lfr/recog/pose/pnp.hpp"
#include "pose/p3p.hpp"

namespace lfr::recog {

namespace {

constexpr std::size_t kMaxCapacity = std::size_t{1} << 24;
constexpr std::uint32_t kSampleSize = 4;  // three for P3P, one to choose among its poses
// Camera-frame depth (metres) below which a point counts as behind the camera.
constexpr float kMinDepth = 1e-6f;

// Steele, Lea and Flood's splitmix64: eight bytes of state, fast, and plenty random for
// drawing samples; seeded per solve() so that results repeat.
class SampleRandom {
 public:
  explicit SampleRandom(std::uint64_t seed) noexcept : state_(seed) {}

  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  // Uniform in [0, n) by Lemire's multiply-shift; the bias, under n / 2^32, does not matter
  // for sampling.
  std::uint32_t below(std::uint32_t n) noexcept {
    return static_cast<std::uint32_t>(((next() >> 32) * n) >> 32);
  }

 private:
  std::uint64_t state_;
};

bool finite(const glm::vec3& v) noexcept {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool finite(const glm::vec2& v) noexcept {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

bool usable(const lf::Intrinsics& k) noexcept {
  return k.valid() && std::isfinite(k.fx) && std::isfinite(k.fy) && std::isfinite(k.cx) &&
         std::isfinite(k.cy);
}

glm::dvec3 bearing(const glm::vec2& px, const lf::Intrinsics& k) noexcept {
  return glm::normalize(glm::dvec3((static_cast<double>(px.x) - k.cx) / k.fx,
                                   (static_cast<double>(px.y) - k.cy) / k.fy, 1.0));
}

// Squared reprojection error in pixels; infinite behind the camera, where no point can be
// an inlier.
float squared_error(const lf::Pose& pose, const glm::vec3& x, const glm::vec2& px,
                    const lf::Intrinsics& k) noexcept {
  const glm::vec3 c = pose.rotation * x + pose.translation;
  if (!(c.z > kMinDepth)) {
    return std::numeric_limits<float>::infinity();
  }
  const float iz = 1.0f / c.z;
  const float du = k.fx * c.x * iz + k.cx - px.x;
  const float dv = k.fy * c.y * iz + k.cy - px.y;
  return du * du + dv * dv;
}

// Samples needed to draw one all-inlier sample with the given confidence, at this inlier
// ratio: log(1 - confidence) / log(1 - ratio^4), at most `cap`.
std::uint32_t needed_iterations(std::uint32_t inliers, std::size_t n, float confidence,
                                std::uint32_t cap) noexcept {
  const double ratio = static_cast<double>(inliers) / static_cast<double>(n);
  const double all_inliers = std::pow(ratio, kSampleSize);
  if (all_inliers >= 1.0) {
    return 1;
  }
  if (!(all_inliers > 0.0)) {
    return cap;
  }
  const double needed =
      std::ceil(std::log(1.0 - static_cast<double>(confidence)) / std::log1p(-all_inliers));
  return needed < static_cast<double>(cap) ? static_cast<std::uint32_t>(std::max(needed, 1.0))
                                           : cap;
}

}  // namespace

struct PnpRansac::Problem {
  std::span<const glm::vec3> object;
  std::span<const glm::vec2> image;
  lf::Intrinsics k;
  float threshold2;  // squared inlier threshold, pixels^2
};

PnpRansac::PnpRansac(std::size_t capacity, const PnpOptions& options)
    : options_(options), mask_(capacity), inlier_object_(capacity), inlier_image_(capacity) {}

expected<PnpRansac, Error> PnpRansac::create(std::size_t capacity, const PnpOptions& o) {
  const bool options_ok = std::isfinite(o.inlier_px) && o.inlier_px > 0.0f && o.confidence > 0.0f &&
                          o.confidence < 1.0f && o.max_iterations > 0 &&
                          o.min_inliers >= kSampleSize;
  if (capacity == 0 || capacity > kMaxCapacity || !options_ok) {
    return unexpected(Error::invalid_input);
  }
  return PnpRansac(capacity, o);
}

// P3P on the first three of the sample; of its poses, the one that reprojects the fourth
// point best, if within the threshold.
bool PnpRansac::hypothesis(const Problem& p, const std::uint32_t (&sample)[4],
                           lf::Pose& out) const noexcept {
  std::array<glm::dvec3, 3> model{};
  std::array<glm::dvec3, 3> bearings{};
  for (std::size_t i = 0; i < 3; ++i) {
    model[i] = glm::dvec3(p.object[sample[i]]);
    bearings[i] = bearing(p.image[sample[i]], p.k);
  }
  std::array<p3p::Solution, 4> solutions{};
  const int count = p3p::solve(model, bearings, solutions);
  float best = p.threshold2;
  bool found = false;
  for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) {
    const lf::Pose pose{glm::mat3(solutions[i].rotation), glm::vec3(solutions[i].translation)};
    const float e = squared_error(pose, p.object[sample[3]], p.image[sample[3]], p.k);
    if (e < best) {
      best = e;
      out = pose;
      found = true;
    }
  }
  return found;
}

// Inliers of `pose` and their summed error; gives up (with a partial count) as soon as the
// points left cannot bring it to `to_beat`.
PnpRansac::Score PnpRansac::score(const Problem& p, const lf::Pose& pose,
                                  std::uint32_t to_beat) const noexcept {
  Score s;
  const std::size_t n = p.object.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (s.inliers + (n - i) < to_beat) {
      break;
    }
    const float e = squared_error(pose, p.object[i], p.image[i], p.k);
    if (e < p.threshold2) {
      ++s.inliers;
      s.error += e;
    }
  }
  return s;
}

// Writes the mask and gathers the inliers of `pose` for refinement; returns their count.
std::uint32_t PnpRansac::mark_inliers(const Problem& p, const lf::Pose& pose) noexcept {
  std::uint32_t count = 0;
  for (std::size_t i = 0; i < p.object.size(); ++i) {
    const bool inlier = squared_error(pose, p.object[i], p.image[i], p.k) < p.threshold2;
    mask_[i] = inlier ? 1 : 0;
    if (inlier) {
      inlier_object_[count] = p.object[i];
      inlier_image_[count] = p.image[i];
      ++count;
    }
  }
  return count;
}

// Refines on the inliers and recounts; once more if the refined pose gained inliers. A
// refined pose that loses inliers is not taken. The mask ends up matching the pose returned.
lf::Pose PnpRansac::refine(const Problem& p, const lf::Pose& pose,
                           std::uint32_t& inliers) noexcept {
  lf::Pose current = pose;
  inliers = mark_inliers(p, current);
  for (int round = 0; round < 2 && options_.refine_iterations > 0; ++round) {
    const lf::Pose refined =
        refine_pose(current, {inlier_object_.data(), inliers}, {inlier_image_.data(), inliers}, p.k,
                    options_.refine_iterations);
    const std::uint32_t count = score(p, refined, 0).inliers;
    if (count < inliers) {
      break;  // mask and gathered inliers are still those of `current`
    }
    const bool grew = count > inliers;
    current = refined;
    inliers = mark_inliers(p, current);
    if (!grew) {
      break;
    }
  }
  return current;
}

expected<PnpResult, Error> PnpRansac::solve(std::span<const glm::vec3> object,
                                            std::span<const glm::vec2> image,
                                            const lf::Intrinsics& k) noexcept {
  mask_count_ = 0;
  if (object.size() != image.size() || object.size() < kSampleSize || !usable(k)) {
    return unexpected(Error::invalid_input);
  }
  if (object.size() > mask_.size()) {
    return unexpected(Error::capacity_exceeded);
  }
  const bool all_finite =
      std::all_of(object.begin(), object.end(), [](const glm::vec3& v) { return finite(v); }) &&
      std::all_of(image.begin(), image.end(), [](const glm::vec2& v) { return finite(v); });
  if (!all_finite) {
    return unexpected(Error::invalid_input);
  }
  const Problem p{object, image, k, options_.inlier_px * options_.inlier_px};
  const auto n = static_cast<std::uint32_t>(object.size());
  SampleRandom random(options_.seed);
  Score best;
  lf::Pose best_pose;
  std::uint32_t needed = options_.max_iterations;
  std::uint32_t iterations = 0;
  for (; iterations < needed; ++iterations) {
    std::uint32_t sample[kSampleSize] = {};
    for (std::uint32_t j = 0; j < kSampleSize; ++j) {
      do {
        sample[j] = random.below(n);
      } while (std::find(sample, sample + j, sample[j]) != sample + j);
    }
    lf::Pose pose;
    if (!hypothesis(p, sample, pose)) {
      continue;
    }
    const Score s = score(p, pose, best.inliers);
    if (s.inliers > best.inliers || (s.inliers == best.inliers && s.error < best.error)) {
      best = s;
      best_pose = pose;
      needed = std::min(needed, needed_iterations(best.inliers, object.size(), options_.confidence,
                                                  options_.max_iterations));
    }
  }
  if (best.inliers < options_.min_inliers) {
    return unexpected(Error::no_match);
  }
  std::uint32_t inliers = 0;
  const lf::Pose pose = refine(p, best_pose, inliers);
  if (inliers < options_.min_inliers) {
    return unexpected(Error::no_match);
  }
  mask_count_ = object.size();
  const double error = score(p, pose, 0).error;
  return PnpResult{pose, inliers,
                   static_cast<float>(std::sqrt(error / static_cast<double>(inliers))), iterations};
}

}  // namespace lfr::recog
