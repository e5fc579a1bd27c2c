#include "lfr/lf/geometry/camera_frame.hpp"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace lfr::lf {

CameraFrame make_camera_frame(const glm::vec3& vertex, const glm::vec3& centre,
                              float radius) noexcept {
  CameraFrame f;
  f.position = centre + radius * vertex;
  const glm::vec3 z = -glm::normalize(vertex);  // forward: towards the centre
  // "Down" in the image is +y of the model unless the camera looks almost along y.
  const glm::vec3 down_hint = std::abs(z.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
  const glm::vec3 x = glm::normalize(glm::cross(down_hint, z));  // right
  const glm::vec3 y = glm::cross(z, x);                          // down
  // glm is column-major: the rows of to_camera are x, y, z.
  f.to_camera = glm::transpose(glm::mat3(x, y, z));
  return f;
}

}  // namespace lfr::lf
