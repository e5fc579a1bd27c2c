#pragma once
// What the light-field ray casters (CpuRenderer, GlesRenderer) derive from a light field
// before the first frame, computed in one place so that both trace the same rays. Internal.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <glm/common.hpp>
#include <glm/vec3.hpp>

#include "lfr/lf/geometry/camera_frame.hpp"
#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/lf/geometry/parabolic_map.hpp"
#include "lfr/lf/render/depth_pyramid.hpp"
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
  // The same box before widening: exactly the bounds of every object texel's surface point.
  glm::vec3 surface_min{1.0f};
  glm::vec3 surface_max{-1.0f};
};

// Narrows [t_in, t_out] to where the ray o + t d lies inside the box [box_min, box_max] (the
// slab test); false when nothing of the span is left. Inline: both ray casters run it per
// pixel.
inline bool clip_to_box(const glm::vec3& o, const glm::vec3& d, const glm::vec3& box_min,
                        const glm::vec3& box_max, float& t_in, float& t_out) noexcept {
  for (int a = 0; a < 3; ++a) {
    const float inv = 1.0f / d[a];
    float t1 = (box_min[a] - o[a]) * inv;
    float t2 = (box_max[a] - o[a]) * inv;
    if (t1 > t2) {
      std::swap(t1, t2);
    }
    t_in = std::max(t_in, t1);
    t_out = std::min(t_out, t2);
  }
  return t_in <= t_out;
}

// The geometry but its boxes (cameras, scales, tolerances): what needs no depth.
[[nodiscard]] RayCastGeometry ray_cast_frame(const LightFieldInfo& info, const Icosphere& sphere,
                                             const ParabolicMap& map,
                                             const RenderSettings& settings);

// The bounds of every object texel's surface point, grown camera by camera (in any order, on
// any thread with a Bounds of its own) from each camera's codes and its pyramid cells.
class SurfaceBox {
 public:
  struct Bounds {
    glm::vec3 lo{std::numeric_limits<float>::infinity()};
    glm::vec3 hi{-std::numeric_limits<float>::infinity()};
    void merge(const Bounds& b) noexcept {
      lo = glm::min(lo, b.lo);
      hi = glm::max(hi, b.hi);
    }
  };
  // `info` must outlive this; `pyramid` only gives its shape here.
  SurfaceBox(const LightFieldInfo& info, const ParabolicMap& map, const DepthPyramid& pyramid);
  // Grows `box` by map `cam`'s `codes` (resolution^2), `pyramid`'s cells of it made from them.
  void grow(const RayCastGeometry& g, std::uint32_t cam, const std::uint16_t* codes,
            const DepthPyramid& pyramid, Bounds& box) const noexcept;

 private:
  // The directions of a pyramid cell's texels (the same in every camera's frame): each is
  // within `spread` of the centre's `mid`.
  struct CellCone {
    glm::vec3 mid;
    float cos_spread;
    float sin_spread;
  };
  const LightFieldInfo* info_;
  bool has_level_;
  std::uint32_t cells_;                // per side at the level tested
  std::vector<glm::vec3> directions_;  // every texel's, in the camera's frame
  std::vector<CellCone> cones_;
};

// The surface box found, and the box the ray casters clip to (widened).
void set_surface_box(RayCastGeometry& g, const LightFieldInfo& info, const ParabolicMap& map,
                     const SurfaceBox::Bounds& box) noexcept;

}  // namespace lfr::lf::detail
