#include "render/ray_cast_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "lfr/lf/storage/codec.hpp"

namespace lfr::lf::detail {
namespace {

// The pyramid level whose cells are tested before their texels: 8x8 texels (level 1). Coarser
// cells bound their points more loosely, so that more of them reach past the box and are
// scanned; finer ones cost more tests than the texels they save.
constexpr std::size_t kBoundsLevel = 1;
constexpr std::uint32_t kCellTexels = 1u << (DepthPyramid::kFirstLevel + kBoundsLevel);

// Grows [lo, hi] by every object texel's surface point of map `cam` in the texel rectangle
// [x0, x1) x [y0, y1); `directions` holds every texel's direction in the camera's frame.
void grow_by_texels(const CameraFrame& c, const glm::mat3& to_model,
                    const std::vector<glm::vec3>& directions, const LightFieldInfo& info,
                    float depth_scale, const std::uint16_t* codes, std::uint32_t x0,
                    std::uint32_t y0, std::uint32_t x1, std::uint32_t y1, glm::vec3& lo,
                    glm::vec3& hi) {
  const std::uint32_t res = info.resolution;
  for (std::uint32_t y = y0; y < y1; ++y) {
    for (std::uint32_t x = x0; x < x1; ++x) {
      const std::size_t t = std::size_t{y} * res + x;
      if (codes[t] == kDepthEmpty) {
        continue;
      }
      const float d = info.depth_near + static_cast<float>(codes[t]) * depth_scale;
      const glm::vec3 p = c.position + d * (to_model * directions[t]);
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  }
}

}  // namespace

RayCastGeometry ray_cast_frame(const LightFieldInfo& info, const Icosphere& sphere,
                               const ParabolicMap& map, const RenderSettings& settings) {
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
  return g;
}

SurfaceBox::SurfaceBox(const LightFieldInfo& info, const ParabolicMap& map,
                       const DepthPyramid& pyramid)
    : info_(&info),
      has_level_(pyramid.level_count() > kBoundsLevel),
      cells_(has_level_ ? pyramid.level_cells(kBoundsLevel) : 1) {
  const std::uint32_t res = info.resolution;
  const float inv_res = 1.0f / static_cast<float>(res);
  directions_.resize(std::size_t{res} * res);
  for (std::uint32_t y = 0; y < res; ++y) {
    for (std::uint32_t x = 0; x < res; ++x) {
      directions_[std::size_t{y} * res + x] = map.to_direction(
          {(static_cast<float>(x) + 0.5f) * inv_res, (static_cast<float>(y) + 0.5f) * inv_res});
    }
  }
  // Every cell's cone: its texel centres span [a, b] in uv, and the farthest direction from
  // the centre's is a corner's (widened a tenth, for the map's curvature across a cell).
  constexpr std::uint32_t side = kCellTexels;
  cones_.resize(std::size_t{cells_} * cells_);
  for (std::uint32_t cy = 0; has_level_ && cy < cells_; ++cy) {
    for (std::uint32_t cx = 0; cx < cells_; ++cx) {
      const std::uint32_t x0 = cx * side;
      const std::uint32_t y0 = cy * side;
      const std::uint32_t x1 = std::min(x0 + side, res);  // the last cells may be cut short
      const std::uint32_t y1 = std::min(y0 + side, res);
      const glm::vec2 a((static_cast<float>(x0) + 0.5f) * inv_res,
                        (static_cast<float>(y0) + 0.5f) * inv_res);
      const glm::vec2 b((static_cast<float>(x1) - 0.5f) * inv_res,
                        (static_cast<float>(y1) - 0.5f) * inv_res);
      const glm::vec3 mid = map.to_direction(0.5f * (a + b));
      float cos_spread = 1.0f;
      for (const glm::vec2& corner : {a, b, glm::vec2(a.x, b.y), glm::vec2(b.x, a.y)}) {
        cos_spread = std::min(cos_spread, glm::dot(mid, map.to_direction(corner)));
      }
      const float spread = 1.1f * std::acos(std::clamp(cos_spread, -1.0f, 1.0f));
      cones_[std::size_t{cy} * cells_ + cx] = {mid, std::cos(spread), std::sin(spread)};
    }
  }
}

// The box of every object texel's surface point, exactly, without unprojecting every texel
// (670 million at 2562 cameras of 512x512): a pyramid cell's points lie within a bound made
// from its direction cone and depth range, and a cell whose bound is inside the box so far
// cannot grow it. Seeded first with one texel of every 32x32 (near the camera's part of the
// box at a tiny cost), only cells at the box's edges are then scanned texel by texel. The
// result does not depend on the order the cameras come in, only how many cells are scanned.
void SurfaceBox::grow(const RayCastGeometry& g, std::uint32_t cam, const std::uint16_t* codes,
                      const DepthPyramid& pyramid, Bounds& box) const noexcept {
  const LightFieldInfo& info = *info_;
  const std::uint32_t res = info.resolution;
  const CameraFrame& c = g.cameras[cam];
  const glm::mat3 to_model = glm::transpose(c.to_camera);
  if (!has_level_) {
    grow_by_texels(c, to_model, directions_, info, g.depth_scale, codes, 0, 0, res, res, box.lo,
                   box.hi);
    return;
  }
  constexpr std::uint32_t kSeedStride = 32;
  for (std::uint32_t y = kSeedStride / 2; y < res; y += kSeedStride) {
    for (std::uint32_t x = kSeedStride / 2; x < res; x += kSeedStride) {
      grow_by_texels(c, to_model, directions_, info, g.depth_scale, codes, x, y, x + 1, y + 1,
                     box.lo, box.hi);
    }
  }
  constexpr std::uint32_t side = kCellTexels;
  for (std::uint32_t cy = 0; cy < cells_; ++cy) {
    for (std::uint32_t cx = 0; cx < cells_; ++cx) {
      const DepthPyramid::Range r = pyramid.cell(cam, kBoundsLevel, cx, cy);
      if (r.empty()) {
        continue;
      }
      // Along the cone's centre from near cos(spread) to far; across it at most
      // far sin(spread).
      const CellCone& cone = cones_[std::size_t{cy} * cells_ + cx];
      const float near = info.depth_near + static_cast<float>(r.min) * g.depth_scale;
      const float far = info.depth_near + static_cast<float>(r.max) * g.depth_scale;
      const glm::vec3 w = to_model * cone.mid;
      const glm::vec3 p0 = c.position + near * cone.cos_spread * w;
      const glm::vec3 p1 = c.position + far * w;
      const glm::vec3 across(far * cone.sin_spread);
      if (glm::all(glm::greaterThanEqual(glm::min(p0, p1) - across, box.lo)) &&
          glm::all(glm::lessThanEqual(glm::max(p0, p1) + across, box.hi))) {
        continue;  // cannot grow the box
      }
      const std::uint32_t x0 = cx * side;
      const std::uint32_t y0 = cy * side;
      grow_by_texels(c, to_model, directions_, info, g.depth_scale, codes, x0, y0,
                     std::min(x0 + side, res), std::min(y0 + side, res), box.lo, box.hi);
    }
  }
}

void set_surface_box(RayCastGeometry& g, const LightFieldInfo& info, const ParabolicMap& map,
                     const SurfaceBox::Bounds& box) noexcept {
  if (box.lo.x > box.hi.x) {
    return;  // no object at all: an empty box that every ray misses
  }
  g.surface_min = box.lo;
  g.surface_max = box.hi;
  // An agreement is within the tolerance of a depth interpolated between texels up to a
  // bilinear footprint away (a texel spans at most 4 / (k res) radians, the map being a
  // stereographic projection): widen by both, generously.
  const float texel_angle = 4.0f / (map.scale() * static_cast<float>(info.resolution));
  const float widen = 2.0f * (g.tolerance + 2.0f * texel_angle * info.depth_far);
  g.box_min = box.lo - widen;
  g.box_max = box.hi + widen;
}

}  // namespace lfr::lf::detail
