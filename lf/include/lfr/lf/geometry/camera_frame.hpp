#pragma once
// Where a light-field camera is and how it is turned: camera i sits at centre + radius *
// vertex_i and looks at the centre. Its frame follows the DESIGN.md convention (x right,
// y down, z forward); the roll around the optical axis is fixed by a world "up" (-y in the
// model frame, or -z for cameras looking nearly along y) so that every tool agrees.

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace lfr::lf {

struct CameraFrame {
  glm::vec3 position{};       // model frame
  glm::mat3 to_camera{1.0f};  // rotation model -> camera (rows are the camera axes)

  [[nodiscard]] glm::vec3 direction_to_camera(const glm::vec3& model_direction) const noexcept {
    return to_camera * model_direction;
  }
  [[nodiscard]] glm::vec3 point_to_camera(const glm::vec3& model_point) const noexcept {
    return to_camera * (model_point - position);
  }
};

// `vertex` is a unit vector (an icosphere vertex).
[[nodiscard]] CameraFrame make_camera_frame(const glm::vec3& vertex, const glm::vec3& centre,
                                            float radius) noexcept;

}  // namespace lfr::lf
