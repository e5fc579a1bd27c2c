#pragma once
// The parabolic map of one light-field camera (paper, Fig. 1c): it stores the directions of
// the hemisphere the camera looks into (towards the object) in a square texture.
//
// Camera-local direction d (unit, +z = the camera's optical axis, towards the centre) at
// angle theta from the axis maps to the disk point q = (d.x, d.y) / (1 + d.z), |q| =
// tan(theta / 2), scaled by k = 1 / tan(theta_max / 2) so that the cone theta <= theta_max
// fills the disk, and then to uv = (k q + 1) / 2 in [0, 1]^2. theta_max = 90 degrees is the
// paper's full hemisphere; a light field whose cameras sit close to the object sees it
// under a smaller cone, and a smaller theta_max spends the texels on the object.
//
// Texel footprint: the map is the orthographic view of a paraboloid mirror, so the solid
// angle per unit of q-area is 4 / (1 + |q|^2)^2. Per texel of an R x R map that is
// dOmega = 4 / (1 + |q|^2)^2 * (2 / (k R))^2: at the rim of a full hemisphere (|q| = 1) a
// texel covers 1/4 of the solid angle it covers at the centre, i.e. resolution is finest at
// the rim, and the disk uses pi/4 (78.5 %) of the square's texels.

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace lfr::lf {

class ParabolicMap {
 public:
  // `max_angle` in radians, in (0, pi/2].
  explicit ParabolicMap(float max_angle) noexcept;

  [[nodiscard]] float max_angle() const noexcept { return max_angle_; }
  // Scale k from the disk of tan(theta/2) to the unit disk.
  [[nodiscard]] float scale() const noexcept { return k_; }

  [[nodiscard]] float cos_max_angle() const noexcept { return cos_max_; }

  // True when the camera-local unit direction lies inside the mapped cone.
  [[nodiscard]] bool covers(const glm::vec3& d) const noexcept { return d.z >= cos_max_; }

  // Camera-local unit direction -> uv in [0, 1]^2 (inside the inscribed disk when covered).
  [[nodiscard]] glm::vec2 to_uv(const glm::vec3& d) const noexcept {
    const float s = k_ / (1.0f + d.z);
    return {0.5f * (d.x * s + 1.0f), 0.5f * (d.y * s + 1.0f)};
  }

  // uv -> camera-local unit direction (exact inverse of to_uv inside the disk).
  [[nodiscard]] glm::vec3 to_direction(const glm::vec2& uv) const noexcept {
    const glm::vec2 q = (uv * 2.0f - 1.0f) / k_;
    const float r2 = glm::dot(q, q);
    const float inv = 1.0f / (1.0f + r2);
    return {2.0f * q.x * inv, 2.0f * q.y * inv, (1.0f - r2) * inv};
  }

  // Solid angle (steradians) covered by one texel at uv in an R x R map.
  [[nodiscard]] float texel_solid_angle(const glm::vec2& uv, int resolution) const noexcept;

 private:
  float max_angle_;
  float k_;
  float cos_max_;
};

}  // namespace lfr::lf
