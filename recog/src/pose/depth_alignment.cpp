#include "pose/depth_alignment.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "pose/six_dof.hpp"

namespace lfr::recog::detail {
namespace {

// A model point whose normal turns further from the camera than this (cosine with the ray)
// is on the far side: an observed point never lies there.
constexpr double kMaxBackFacing = 0.3;
// Steps smaller than these end the alignment (radians, radii).
constexpr double kMinRotationStep = 1e-5;
constexpr double kMinTranslationStep = 1e-5;
// Too few pairs, and a step would be fitted to noise.
constexpr std::size_t kMinPairs = 12;
// Directions of the pose whose curvature is below this share of the largest are left where
// they are (solve_determined): after scaling the rotation by the radius, a shape that pins
// all six down has its curvatures within a factor of a hundred or so of each other.
constexpr double kDetermined = 0.002;
// The silhouette check looks at about this many of the model's points.
constexpr std::size_t kOverflowSamples = 1000;

struct Pairing {
  Normal normal;
  std::size_t within = 0;  // pairs within end_reach
};

Pairing linearise(const SurfaceModel& model, std::span<const glm::vec3> observed,
                  const DoublePose& pose, double reach, double end_reach) noexcept {
  Pairing out;
  const double radius = model.radius();
  const glm::dmat3 to_object = glm::transpose(pose.r);
  const double huber = reach / 3.0;
  for (const glm::vec3& o : observed) {
    const glm::dvec3 p(o);
    const glm::dvec3 x = to_object * (p - pose.t);
    const SurfacePoint* s = model.nearest(glm::vec3(x));
    if (s == nullptr) {
      continue;
    }
    const glm::dvec3 q = pose.r * glm::dvec3(s->position);  // rotated, not yet moved
    const glm::dvec3 m = q + pose.t;
    const glm::dvec3 n = pose.r * glm::dvec3(s->normal);
    if (glm::dot(n, m) > kMaxBackFacing * glm::length(m)) {
      continue;
    }
    const double distance = glm::length(glm::dvec3(s->position) - x);
    if (distance > reach) {
      continue;
    }
    out.within += distance <= end_reach ? 1U : 0U;
    const double r = glm::dot(n, m - p);
    const double w = std::fabs(r) <= huber ? 1.0 : std::sqrt(huber / std::fabs(r));
    // Rotation in radians times the radius: the same units as the translation, so that
    // one damping weighs both alike.
    const glm::dvec3 jw = glm::cross(q, n) / radius;
    accumulate(out.normal, {w * jw.x, w * jw.y, w * jw.z, w * n.x, w * n.y, w * n.z}, w * r);
    ++out.normal.used;
  }
  symmetrise(out.normal.h);
  return out;
}

}  // namespace

float silhouette_overflow(const SurfaceModel& model, const lf::Pose& pose, const lf::Intrinsics& k,
                          std::span<const std::uint8_t> foreground) noexcept {
  const auto points = model.points();
  if (points.empty() || foreground.size() != k.pixels()) {
    return 1.0f;
  }
  const std::size_t stride = std::max<std::size_t>(1, points.size() / kOverflowSamples);
  std::size_t facing = 0;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < points.size(); i += stride) {
    const glm::vec3 m = pose.rotation * points[i].position + pose.translation;
    if (!(m.z > 0.0f) || glm::dot(pose.rotation * points[i].normal, m) >= 0.0f) {
      continue;
    }
    ++facing;
    const float u = k.fx * m.x / m.z + k.cx;
    const float v = k.fy * m.y / m.z + k.cy;
    const bool inside =
        u >= 0.0f && v >= 0.0f && u < static_cast<float>(k.width) &&
        v < static_cast<float>(k.height) &&
        foreground[static_cast<std::size_t>(v) * k.width + static_cast<std::size_t>(u)] != 0;
    outside += inside ? 0U : 1U;
  }
  return facing == 0 ? 1.0f : static_cast<float>(outside) / static_cast<float>(facing);
}

Alignment align_to_surface(const SurfaceModel& model, std::span<const glm::vec3> observed,
                           const lf::Pose& start, const AlignOptions& o) noexcept {
  Alignment out;
  out.pose = start;
  if (!model.ready() || observed.size() < kMinPairs || o.iterations == 0) {
    return out;
  }
  const double radius = model.radius();
  const double end_reach = o.end_reach * radius;
  DoublePose pose{glm::dmat3(start.rotation), glm::dvec3(start.translation)};
  const std::uint32_t shrinking = std::max(1U, o.iterations / 2);
  for (std::uint32_t it = 0; it < o.iterations; ++it) {
    const double f = std::min(1.0, static_cast<double>(it) / static_cast<double>(shrinking));
    const double reach = radius * o.start_reach * std::pow(o.end_reach / o.start_reach, f);
    Pairing pairing = linearise(model, observed, pose, reach, end_reach);
    if (pairing.normal.used < kMinPairs) {
      break;
    }
    // Damping of a share of the mean curvature (AlignOptions::damping).
    double trace = 0.0;
    for (std::size_t i = 0; i < 6; ++i) {
      trace += pairing.normal.h[i][i];
    }
    Vector6 b{};
    for (std::size_t i = 0; i < 6; ++i) {
      pairing.normal.h[i][i] += o.damping * trace / 6.0 + 1e-12;
      b[i] = -pairing.normal.g[i];
    }
    Vector6 step{};
    if (!solve_determined(pairing.normal.h, b, kDetermined, step)) {
      break;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      step[i] /= radius;  // back to radians
    }
    pose = moved_by(pose, step);
    ++out.iterations;
    const double rotation = std::sqrt(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
    const double translation =
        std::sqrt(step[3] * step[3] + step[4] * step[4] + step[5] * step[5]) / radius;
    if (f >= 1.0 && rotation < kMinRotationStep && translation < kMinTranslationStep) {
      break;
    }
  }
  const Pairing last = linearise(model, observed, pose, end_reach, end_reach);
  out.inlier_share = static_cast<float>(last.within) / static_cast<float>(observed.size());
  out.pose = {glm::mat3(pose.r), glm::vec3(pose.t)};
  return out;
}

}  // namespace lfr::recog::detail
