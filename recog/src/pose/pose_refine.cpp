// refine_pose: Levenberg-Marquardt on the reprojection error, six parameters.
//
// The pose moves as R' = exp([w]x) R, t' = t + d: a rotation vector w applied in the camera
// frame and a translation step d, so a camera point X = R x + t moves by w x (R x) + d and
// the Jacobian of the projection is cheap and exact at w = 0. The rotation stays a rotation
// (no re-orthonormalising), and there is no gimbal lock as with Euler angles.

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "lfr/recog/pose/pnp.hpp"
#include "pose/six_dof.hpp"

namespace lfr::recog {

namespace {

// Points nearer than this in z (metres) project to nonsense and are left out of a step.
constexpr double kRefineMinDepth = 1e-6;
constexpr double kInitialDamping = 1e-3;
constexpr double kMinDamping = 1e-9;
constexpr double kMaxDamping = 1e10;
// A step that lowers the cost by less than this fraction is the last one.
constexpr double kConverged = 1e-12;

using detail::accumulate;
using detail::DoublePose;
using detail::Matrix6;
using detail::moved_by;
using detail::Normal;
using detail::solve_ldlt;
using detail::symmetrise;
using detail::Vector6;

Normal linearise(const DoublePose& pose, std::span<const glm::vec3> object,
                 std::span<const glm::vec2> image, const lf::Intrinsics& k) noexcept {
  Normal n;
  for (std::size_t i = 0; i < object.size(); ++i) {
    const glm::dvec3 q = pose.r * glm::dvec3(object[i]);
    const glm::dvec3 x = q + pose.t;
    if (!(x.z > kRefineMinDepth)) {
      continue;
    }
    const double iz = 1.0 / x.z;
    const glm::dvec3 du(k.fx * iz, 0.0, -k.fx * x.x * iz * iz);
    const glm::dvec3 dv(0.0, k.fy * iz, -k.fy * x.y * iz * iz);
    // d/dw of du . (w x q) is q x du.
    const glm::dvec3 wu = glm::cross(q, du);
    const glm::dvec3 wv = glm::cross(q, dv);
    accumulate(n, {wu.x, wu.y, wu.z, du.x, du.y, du.z},
               k.fx * x.x * iz + k.cx - static_cast<double>(image[i].x));
    accumulate(n, {wv.x, wv.y, wv.z, dv.x, dv.y, dv.z},
               k.fy * x.y * iz + k.cy - static_cast<double>(image[i].y));
    ++n.used;
  }
  symmetrise(n.h);
  return n;
}

// One damped step from `n`; Marquardt's scaling by the diagonal keeps the damping
// meaningful across radians and metres.
bool damped_step(const Normal& n, double lambda, Vector6& step) noexcept {
  Matrix6 a = n.h;
  Vector6 b{};
  double trace = 0.0;
  for (std::size_t i = 0; i < 6; ++i) {
    trace += n.h[i][i];
  }
  for (std::size_t i = 0; i < 6; ++i) {
    a[i][i] += lambda * (n.h[i][i] + 1e-12 * trace);
    b[i] = -n.g[i];
  }
  return solve_ldlt(a, b, step);
}

}  // namespace

lf::Pose refine_pose(const lf::Pose& initial, std::span<const glm::vec3> object,
                     std::span<const glm::vec2> image, const lf::Intrinsics& k,
                     std::uint32_t iterations) noexcept {
  if (object.size() != image.size() || object.size() < 3 || !k.valid()) {
    return initial;
  }
  DoublePose pose{glm::dmat3(initial.rotation), glm::dvec3(initial.translation)};
  Normal n = linearise(pose, object, image, k);
  if (n.used < 3) {
    return initial;
  }
  double lambda = kInitialDamping;
  bool moved = false;
  for (std::uint32_t it = 0; it < iterations && lambda < kMaxDamping; ++it) {
    Vector6 step{};
    if (!damped_step(n, lambda, step)) {
      lambda *= 10.0;
      continue;
    }
    const DoublePose candidate = moved_by(pose, step);
    const Normal next = linearise(candidate, object, image, k);
    // A step that drops a point behind the camera would look cheaper than it is.
    if (next.used < n.used || !(next.cost < n.cost)) {
      lambda *= 10.0;
      continue;
    }
    const bool converged = n.cost - next.cost <= kConverged * n.cost;
    pose = candidate;
    n = next;
    moved = true;
    lambda = std::max(lambda * 0.1, kMinDamping);
    if (converged) {
      break;
    }
  }
  if (!moved) {
    return initial;
  }
  return {glm::mat3(pose.r), glm::vec3(pose.t)};
}

}  // namespace lfr::recog
