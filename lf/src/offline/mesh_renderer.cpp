#include "lfr/lf/offline/mesh_renderer.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace lfr::lf {

expected<void, Error> MeshRenderer::render(const Intrinsics& k, const Pose& pose,
                                           const ViewBuffers& out, int samples) const {
  const std::size_t n = k.pixels();
  if (!k.valid() || samples < 1 || samples > 8 || (!out.rgb.empty() && out.rgb.size() != n * 3) ||
      (!out.depth.empty() && out.depth.size() != n) ||
      (!out.mask.empty() && out.mask.size() != n)) {
    return unexpected(Error::invalid_argument);
  }
  const glm::mat3 to_model = glm::transpose(pose.rotation);
  const glm::vec3 origin = pose.camera_centre();
  const float far = 1e4f;
  for (std::uint32_t y = 0; y < k.height; ++y) {
    for (std::uint32_t x = 0; x < k.width; ++x) {
      const std::size_t i = std::size_t{y} * k.width + x;
      glm::vec3 colour(0.0f);
      int hits = 0;
      for (int sy = 0; sy < samples; ++sy) {
        for (int sx = 0; sx < samples; ++sx) {
          const float px =
              static_cast<float>(x) + (static_cast<float>(sx) + 0.5f) / static_cast<float>(samples);
          const float py =
              static_cast<float>(y) + (static_cast<float>(sy) + 0.5f) / static_cast<float>(samples);
          const glm::vec3 d_cam((px - k.cx) / k.fx, (py - k.cy) / k.fy, 1.0f);
          const glm::vec3 d = glm::normalize(to_model * d_cam);
          if (const auto hit = bvh_.intersect(origin, d, far)) {
            colour += mesh_.surface_colour(hit->triangle, hit->b1, hit->b2);
            ++hits;
          }
        }
      }
      // Depth and mask from the pixel centre, so they do not depend on `samples`.
      const glm::vec3 d_cam((static_cast<float>(x) + 0.5f - k.cx) / k.fx,
                            (static_cast<float>(y) + 0.5f - k.cy) / k.fy, 1.0f);
      const glm::vec3 d_unit = glm::normalize(to_model * d_cam);
      const auto centre_hit = bvh_.intersect(origin, d_unit, far);
      if (!out.depth.empty()) {
        // z = distance along the ray times the cosine to the optical axis.
        out.depth[i] = centre_hit ? centre_hit->t / glm::length(d_cam) : 0.0f;
      }
      if (!out.mask.empty()) {
        out.mask[i] = centre_hit ? 255 : 0;
      }
      if (!out.rgb.empty()) {
        const glm::vec3 c = hits > 0 ? colour / static_cast<float>(hits) : glm::vec3(0.0f);
        for (int ch = 0; ch < 3; ++ch) {
          out.rgb[i * 3 + static_cast<std::size_t>(ch)] =
              static_cast<std::uint8_t>(std::lround(std::clamp(c[ch], 0.0f, 1.0f) * 255.0f));
        }
      }
    }
  }
  return {};
}

}  // namespace lfr::lf
