#include "lfr/lf/geometry/view.hpp"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace lfr::lf {

glm::vec3 Pose::camera_centre() const noexcept {
  return -(glm::transpose(rotation) * translation);
}

Pose Pose::from_axis_angle(const glm::vec3& rotation_vector,
                           const glm::vec3& translation) noexcept {
  Pose p;
  p.translation = translation;
  const float angle = glm::length(rotation_vector);
  if (angle < 1e-12f) {
    return p;
  }
  // Rodrigues: R = I + sin(a) K + (1 - cos(a)) K^2, K the cross-product matrix of the axis.
  const glm::vec3 k = rotation_vector / angle;
  const glm::mat3 K(0.0f, k.z, -k.y,   // column 0
                    -k.z, 0.0f, k.x,   // column 1
                    k.y, -k.x, 0.0f);  // column 2
  p.rotation = glm::mat3(1.0f) + std::sin(angle) * K + (1.0f - std::cos(angle)) * (K * K);
  return p;
}

Pose Pose::look_at(const glm::vec3& eye, const glm::vec3& target, const glm::vec3& down) noexcept {
  const glm::vec3 z = glm::normalize(target - eye);
  glm::vec3 x = glm::cross(down, z);
  if (glm::length(x) < 1e-6f) {
    x = glm::cross(std::abs(z.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0), z);
  }
  x = glm::normalize(x);
  const glm::vec3 y = glm::cross(z, x);
  Pose p;
  p.rotation = glm::transpose(glm::mat3(x, y, z));  // rows are the camera axes
  p.translation = -(p.rotation * eye);
  return p;
}

LFR_DEFINE_NAMED_ENUM(RenderMode, LFR_LF_RENDER_MODES)

}  // namespace lfr::lf
