#pragma once
// Synthetic 2D-3D correspondences for the PnP tests, the allocation test and the OpenCV
// oracle: a random pose (rotation uniform on SO(3), 0.3 to 1.0 m away), model points in a
// 0.1 m ball (or disc), seen by a 640 x 480 camera, with pixel noise and gross outliers.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "lfr/lf/geometry/view.hpp"

namespace lfr::testing::pnp {

inline lf::Intrinsics vga_camera() {
  return {525.0f, 525.0f, 319.5f, 239.5f, 640, 480};
}

struct SceneSpec {
  std::size_t points = 50;
  double outlier_ratio = 0.0;  // of points, replaced by random pixels
  float noise_px = 0.0f;       // Gaussian, on the inliers
  bool coplanar = false;       // model points on z = 0
};

struct Scene {
  lf::Pose truth;
  std::vector<glm::vec3> object;
  std::vector<glm::vec2> image;
  std::vector<std::uint8_t> inlier;  // 1 where image[i] is object[i]'s (noisy) projection
};

// A unit quaternion from four Gaussians is uniform on the sphere, so its rotation is
// uniform on SO(3).
inline glm::mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  glm::quat q(g(rng), g(rng), g(rng), g(rng));
  return glm::mat3_cast(glm::normalize(q));
}

inline glm::vec2 project(const lf::Pose& pose, const glm::vec3& x, const lf::Intrinsics& k) {
  const glm::vec3 c = pose.rotation * x + pose.translation;
  return {k.fx * c.x / c.z + k.cx, k.fy * c.y / c.z + k.cy};
}

inline glm::vec3 random_point(std::mt19937& rng, bool coplanar) {
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  for (;;) {
    const glm::vec3 p(u(rng), u(rng), coplanar ? 0.0f : u(rng));
    if (glm::dot(p, p) <= 0.01f) {
      return p;
    }
  }
}

inline Scene make_scene(std::mt19937& rng, const SceneSpec& spec) {
  const lf::Intrinsics k = vga_camera();
  std::uniform_real_distribution<float> distance(0.3f, 1.0f);
  std::uniform_real_distribution<float> lateral(-0.05f, 0.05f);
  std::uniform_real_distribution<float> px(0.0f, 640.0f);
  std::uniform_real_distribution<float> py(0.0f, 480.0f);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  Scene s;
  const float d = distance(rng);
  s.truth.rotation = random_rotation(rng);
  s.truth.translation = {lateral(rng) * d, lateral(rng) * d, d};
  const auto outliers = static_cast<std::size_t>(std::lround(spec.outlier_ratio * spec.points));
  for (std::size_t i = 0; i < spec.points; ++i) {
    const glm::vec3 x = random_point(rng, spec.coplanar);
    const glm::vec2 exact = project(s.truth, x, k);
    glm::vec2 seen = exact + spec.noise_px * glm::vec2(noise(rng), noise(rng));
    const bool inlier = i >= outliers;
    if (!inlier) {
      // Far enough from the truth that no threshold in use could take it for an inlier.
      do {
        seen = {px(rng), py(rng)};
      } while (glm::distance(seen, exact) < 20.0f);
    }
    s.object.push_back(x);
    s.image.push_back(seen);
    s.inlier.push_back(inlier ? 1 : 0);
  }
  // Outliers first would be a pattern a sampler could exploit by accident; shuffle.
  std::vector<std::size_t> order(spec.points);
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
  }
  std::shuffle(order.begin(), order.end(), rng);
  Scene shuffled{s.truth, {}, {}, {}};
  for (const std::size_t i : order) {
    shuffled.object.push_back(s.object[i]);
    shuffled.image.push_back(s.image[i]);
    shuffled.inlier.push_back(s.inlier[i]);
  }
  return shuffled;
}

// Angle of R_a^T R_b in degrees, from both the sine and the cosine so that small angles
// keep their digits.
inline double rotation_error_deg(const glm::mat3& a, const glm::mat3& b) {
  const glm::dmat3 d = glm::transpose(glm::dmat3(a)) * glm::dmat3(b);
  const glm::dvec3 axis(d[1][2] - d[2][1], d[2][0] - d[0][2], d[0][1] - d[1][0]);
  const double c = 0.5 * (d[0][0] + d[1][1] + d[2][2] - 1.0);
  return std::atan2(0.5 * glm::length(axis), c) * 180.0 / 3.14159265358979323846;
}

inline double translation_error_m(const glm::vec3& a, const glm::vec3& b) {
  return glm::length(glm::dvec3(a) - glm::dvec3(b));
}

}  // namespace lfr::testing::pnp
