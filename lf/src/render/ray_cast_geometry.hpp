#pragma once
// What the light-field ray casters (CpuRenderer, GlesRenderer) derive from a light field
// before the first frame, computed in one place so that both trace the same rays. Internal.

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/lf/geometry/camera_frame.hpp"
#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/lf/geometry/parabolic_map.hpp"
#include "lfr/lf/render/render_settings.hpp"
#include "lfr/lf/storage/light_field_file.hpp"

namespace lfr::lf::detail {

struct RayCastGeometry {
  std::vector<CameraFrame> cameras;  // one per icosphere vertex
  float depth_scale = 0.0f;          // metres per depth code
  float tolerance = 0.0f;            // metres
  float discard = 0.0f;              // metres: a camera disagreeing by more is left out
  // Texels per unit of the parabolic disk coordinate q: the radius of the smallest circle a
  // straight line's image in a map can lie on.
  float texels_per_q = 0.0f;
  float half_res = 0.0f;
  // Where the maps see the object (model frame), widened by what a depth agreement can be
  // off: rays that miss it cannot agree anywhere, and the rest start sampling at it. Empty
  // (min > max) when the maps hold no object.
  glm::vec3 box_min{1.0f};
  glm::vec3 box_max{-1.0f};
};

// `depth`: every camera's map of depth codes, map after map.
[[nodiscard]] RayCastGeometry ray_cast_geometry(const LightFieldInfo& info, const Icosphere& sphere,
                                                const ParabolicMap& map, const std::uint16_t* depth,
                                                const RenderSettings& settings);

}  // namespace lfr::lf::detail
