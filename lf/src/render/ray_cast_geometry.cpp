#include "render/ray_cast_geometry.hpp"

#include <limits>

#include <glm/common.hpp>
#include <glm/matrix.hpp>

#include "lfr/lf/storage/codec.hpp"

namespace lfr::lf::detail {

RayCastGeometry ray_cast_geometry(const LightFieldInfo& info, const Icosphere& sphere,
                                  const ParabolicMap& map, const std::uint16_t* depth,
                                  const RenderSettings& settings) {
  RayCastGeometry g;
  const std::uint32_t res = info.resolution;
  g.depth_scale = (info.depth_far - info.depth_near) / static_cast<float>(kDepthMaxCode);
  g.tolerance = settings.tolerance * info.object_radius;
  g.discard = settings.tolerance * settings.discard_factor * info.object_radius;
  g.texels_per_q = 0.5f * map.scale() * static_cast<float>(res);
  g.half_res = 0.5f * static_cast<float>(res);
  g.cameras.reserve(info.cameras);
  for (const glm::vec3& v : sphere.vertices()) {
    g.cameras.push_back(make_camera_frame(v, info.centre, info.camera_radius));
  }
  // Every texel's surface point: the texel directions are the same in every camera's frame.
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  const std::size_t texels = std::size_t{res} * res;
  glm::vec3 lo(kInfinity);
  glm::vec3 hi(-kInfinity);
  for (std::uint32_t cam = 0; cam < info.cameras; ++cam) {
    const CameraFrame& c = g.cameras[cam];
    const glm::mat3 to_model = glm::transpose(c.to_camera);
    const std::uint16_t* codes = depth + cam * texels;
    for (std::uint32_t y = 0; y < res; ++y) {
      for (std::uint32_t x = 0; x < res; ++x) {
        const std::uint16_t code = codes[std::size_t{y} * res + x];
        if (code == kDepthEmpty) {
          continue;
        }
        const glm::vec2 uv((static_cast<float>(x) + 0.5f) / static_cast<float>(res),
                           (static_cast<float>(y) + 0.5f) / static_cast<float>(res));
        const float d = info.depth_near + static_cast<float>(code) * g.depth_scale;
        const glm::vec3 p = c.position + d * (to_model * map.to_direction(uv));
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
    }
  }
  if (lo.x > hi.x) {
    return g;  // no object at all: an empty box that every ray misses
  }
  // An agreement is within the tolerance of a depth interpolated between texels up to a
  // bilinear footprint away (a texel spans at most 4 / (k res) radians, the map being a
  // stereographic projection): widen by both, generously.
  const float texel_angle = 4.0f / (map.scale() * static_cast<float>(res));
  const float widen = 2.0f * (g.tolerance + 2.0f * texel_angle * info.depth_far);
  g.box_min = lo - widen;
  g.box_max = hi + widen;
  return g;
}

}  // namespace lfr::lf::detail
