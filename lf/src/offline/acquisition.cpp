#include "lfr/lf/offline/acquisition.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "lfr/lf/geometry/camera_frame.hpp"
#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/lf/geometry/parabolic_map.hpp"
#include "lfr/lf/offline/mesh_bvh.hpp"
#include "offline/camera_workers.hpp"
#include "render/colour_byte.hpp"

namespace lfr::lf {
namespace {

constexpr float kConeMargin = 1.03f;  // a little beyond the bounding cone: silhouettes stay in

std::uint16_t depth_code(float depth, float near, float far) {
  const float q = (depth - near) / (far - near) * static_cast<float>(kDepthMaxCode);
  return static_cast<std::uint16_t>(
      std::lround(std::clamp(q, 0.0f, static_cast<float>(kDepthMaxCode))));
}

void acquire_camera(const Mesh& mesh, const MeshBvh& bvh, const CameraFrame& frame,
                    const ParabolicMap& map, const LightFieldInfo& info, float depth_noise,
                    std::uint64_t seed, std::byte* colour, std::byte* depth) {
  const std::uint32_t r = info.resolution;
  const glm::mat3 to_model = glm::transpose(frame.to_camera);
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  for (std::uint32_t y = 0; y < r; ++y) {
    for (std::uint32_t x = 0; x < r; ++x) {
      const std::size_t i = std::size_t{y} * r + x;
      const glm::vec2 uv((static_cast<float>(x) + 0.5f) / static_cast<float>(r),
                         (static_cast<float>(y) + 0.5f) / static_cast<float>(r));
      std::uint16_t code = kDepthEmpty;
      glm::vec3 c(0.0f);
      if (glm::length(uv - glm::vec2(0.5f)) <= 0.5f) {
        const glm::vec3 d = to_model * map.to_direction(uv);
        if (const auto hit = bvh.intersect(frame.position, d, info.depth_far * 2.0f)) {
          float t = hit->t;
          if (depth_noise > 0.0f) {
            t += noise(rng) * depth_noise * t * t;
          }
          code = depth_code(t, info.depth_near, info.depth_far);
          c = mesh.surface_colour(hit->triangle, hit->b1, hit->b2);
        }
      }
      colour[i * 3 + 0] = static_cast<std::byte>(detail::to_u8(c.r));
      colour[i * 3 + 1] = static_cast<std::byte>(detail::to_u8(c.g));
      colour[i * 3 + 2] = static_cast<std::byte>(detail::to_u8(c.b));
      std::memcpy(depth + i * 2, &code, 2);
    }
  }
}

}  // namespace

expected<AcquiredLightField, Error> acquire(const Mesh& mesh, const AcquisitionOptions& options) {
  if (!mesh.is_consistent() || mesh.triangles.empty() || options.codec != Codec::raw ||
      !(options.camera_distance > 1.0f) || options.depth_noise < 0.0f || options.max_angle < 0.0f ||
      options.max_angle > std::numbers::pi_v<float> / 2.0f) {
    return unexpected(Error::invalid_argument);
  }
  auto sphere = Icosphere::create(options.level);
  if (!sphere) {
    return unexpected(sphere.error());
  }
  const BoundingSphere bounds = mesh.bounding_sphere();
  AcquiredLightField out;
  LightFieldInfo& info = out.info;
  info.level = options.level;
  info.cameras = static_cast<std::uint32_t>(sphere->vertices().size());
  info.resolution = options.resolution;
  info.codec = options.codec;
  info.object_radius = bounds.radius;
  info.camera_radius = bounds.radius * options.camera_distance;
  info.centre = bounds.centre;
  info.scale = options.source_scale;
  info.max_angle = options.max_angle > 0.0f
                       ? options.max_angle
                       : std::min(std::numbers::pi_v<float> / 2.0f,
                                  std::asin(1.0f / options.camera_distance) * kConeMargin);
  info.depth_near = info.camera_radius - info.object_radius;
  info.depth_far = info.camera_radius + info.object_radius;
  if (!info.set_name(options.name)) {
    return unexpected(Error::invalid_argument);
  }
  if (auto ok = validate(info); !ok) {
    return unexpected(ok.error());
  }
  const std::size_t colour_bytes = colour_map_bytes(info.codec, info.resolution);
  const std::size_t depth_bytes = depth_map_bytes(info.codec, info.resolution);
  out.colour.resize(colour_bytes * info.cameras);
  out.depth.resize(depth_bytes * info.cameras);

  const MeshBvh bvh(mesh);
  const ParabolicMap map(info.max_angle);
  detail::for_each_camera(
      info.cameras, options.threads,
      [&](std::uint32_t cam) {
        const CameraFrame frame =
            make_camera_frame(sphere->vertices()[cam], info.centre, info.camera_radius);
        acquire_camera(mesh, bvh, frame, map, info, options.depth_noise,
                       options.seed * 1000003u + cam, out.colour.data() + cam * colour_bytes,
                       out.depth.data() + cam * depth_bytes);
      },
      options.progress);
  return out;
}

}  // namespace lfr::lf
