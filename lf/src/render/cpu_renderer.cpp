#include "lfr/lf/render/cpu_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "lfr/lf/geometry/camera_frame.hpp"
#include "lfr/lf/storage/block_texels.hpp"
#include "lfr/lf/storage/etc_texels.hpp"
#include "render/colour_byte.hpp"
#include "render/cpu_warp.hpp"
#include "render/ray_cast_geometry.hpp"

namespace lfr::lf {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
// Stretch lengths (in samples) that `fast` tries to skip whole: it starts and grows up to
// kLongestStretch, halves near a surface, and samples a stretch of kShortestStretch or fewer.
constexpr std::uint32_t kLongestStretch = 64;
constexpr std::uint32_t kShortestStretch = 8;
// Slack in depth codes for rounding differences between a bound and a sample.
constexpr float kCodeSlack = 0.5f;

// A camera's maps as the samplers read them: decoded codes and RGB8 in memory, or bc1_bc4's or
// etc2_eac's blocks decoded texel by texel where the file holds them (PreparedMaps::blocks).
struct DecodedMaps {
  const std::uint16_t* depth;
  const std::uint8_t* colour;
  std::uint32_t resolution;
  [[nodiscard]] std::uint16_t code(std::uint32_t tx, std::uint32_t ty) const noexcept {
    return depth[std::size_t{ty} * resolution + tx];
  }
  [[nodiscard]] glm::vec3 rgb(std::uint32_t tx, std::uint32_t ty) const noexcept {
    const std::uint8_t* c = colour + (std::size_t{ty} * resolution + tx) * 3;
    return {c[0], c[1], c[2]};
  }
};
struct BlockMaps {
  const std::byte* depth;
  const std::byte* colour;
  std::uint32_t blocks_across;
  [[nodiscard]] std::uint16_t code(std::uint32_t tx, std::uint32_t ty) const noexcept {
    return bc4_depth_texel(block_of(depth, blocks_across, 8, tx, ty), texel_in_block(tx, ty));
  }
  [[nodiscard]] glm::vec3 rgb(std::uint32_t tx, std::uint32_t ty) const noexcept {
    std::uint8_t c[3];
    bc1_texel(block_of(colour, blocks_across, 8, tx, ty), texel_in_block(tx, ty), c);
    return {c[0], c[1], c[2]};
  }
};

// etc2_eac: EAC R11 depth, its coverage the ETC2 colour block's punch-through alpha.
struct EtcMaps {
  const std::byte* depth;
  const std::byte* colour;
  std::uint32_t blocks_across;
  [[nodiscard]] std::uint16_t code(std::uint32_t tx, std::uint32_t ty) const noexcept {
    const unsigned x = tx & 3u;
    const unsigned y = ty & 3u;
    if (!etc::texel_opaque(get_be64(block_of(colour, blocks_across, 8, tx, ty)), x, y)) {
      return kDepthEmpty;
    }
    return etc::eac_depth_texel(get_be64(block_of(depth, blocks_across, 8, tx, ty)), x, y);
  }
  [[nodiscard]] glm::vec3 rgb(std::uint32_t tx, std::uint32_t ty) const noexcept {
    std::uint8_t c[3];
    etc::texel_colour(get_be64(block_of(colour, blocks_across, 8, tx, ty)), tx & 3u, ty & 3u, c);
    return {c[0], c[1], c[2]};
  }
};

// Camera `cam`'s maps among every camera's, map after map.
DecodedMaps decoded_maps(const std::uint16_t* depth, const std::uint8_t* colour,
                         std::uint32_t resolution, std::uint32_t cam) noexcept {
  const std::size_t base = std::size_t{cam} * resolution * resolution;
  return {depth + base, colour + base * 3, resolution};
}
template <class Maps>
Maps block_maps(const std::byte* depth, const std::byte* colour, std::uint32_t resolution,
                std::uint32_t cam) noexcept {
  const std::size_t base = std::size_t{cam} * resolution * resolution / 2;  // 8 bytes a block
  return {depth + base, colour + base, resolution / 4};
}

// The bilinear footprint of continuous texel coordinates (texel i spans [i, i + 1)): its
// upper-left texel and the weights of the texels right of and below it.
struct Footprint {
  int x0;
  int y0;
  float ax;
  float ay;
};
Footprint footprint_of(const glm::vec2& texel) noexcept {
  const float x = texel.x - 0.5f;
  const float y = texel.y - 0.5f;
  const float fx = std::floor(x);
  const float fy = std::floor(y);
  return {static_cast<int>(fx), static_cast<int>(fy), x - fx, y - fy};
}

// Bilinear footprint: calls f(tx, ty, depth code, weight) for each of the (up to) four texels
// around the continuous position `texel` that lie in the map and see the object (depth code
// not empty); returns the weights' sum, which is 1 inside the object and falls off across its
// silhouette.
template <class Maps, class F>
float for_each_object_texel(const Maps& maps, std::uint32_t resolution, const glm::vec2& texel,
                            F&& f) noexcept {
  const auto [x0, y0, ax, ay] = footprint_of(texel);
  const int r = static_cast<int>(resolution);
  float weight = 0.0f;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 2; ++i) {
      const int tx = x0 + i;
      const int ty = y0 + j;
      if (tx < 0 || ty < 0 || tx >= r || ty >= r) {
        continue;
      }
      const auto ux = static_cast<std::uint32_t>(tx);
      const auto uy = static_cast<std::uint32_t>(ty);
      const std::uint16_t code = maps.code(ux, uy);
      if (code == kDepthEmpty) {
        continue;
      }
      const float w = (i == 0 ? 1.0f - ax : ax) * (j == 0 ? 1.0f - ay : ay);
      f(ux, uy, code, w);
      weight += w;
    }
  }
  return weight;
}

// The bilinear depth code's sum and weight (depth_at's), from either kind of maps.
template <class Maps>
float depth_code_sum(const Maps& maps, std::uint32_t resolution, const glm::vec2& texel,
                     float& sum) noexcept {
  return for_each_object_texel(maps, resolution, texel,
                               [&](std::uint32_t, std::uint32_t, std::uint16_t code, float w) {
                                 sum += w * static_cast<float>(code);
                               });
}

// The bilinear depth code's and colour's sums and weight (probe's), from either kind of maps.
template <class Maps>
float depth_and_colour_sums(const Maps& maps, std::uint32_t resolution, const glm::vec2& texel,
                            float& code_sum, glm::vec3& colour_sum) noexcept {
  return for_each_object_texel(
      maps, resolution, texel,
      [&](std::uint32_t tx, std::uint32_t ty, std::uint16_t code, float w) {
        code_sum += w * static_cast<float>(code);
        colour_sum += w * maps.rgb(tx, ty);
      });
}

}  // namespace

CpuRenderer::CpuRenderer(std::shared_ptr<const PreparedLightField> prepared)
    : prepared_(std::move(prepared)),
      info_(prepared_->info()),
      settings_(prepared_->settings()),
      sphere_(&prepared_->sphere()),
      map_(prepared_->map()),
      colour_(prepared_->colour()),
      depth_(prepared_->depth()),
      colour_blocks_(prepared_->colour_blocks()),
      depth_blocks_(prepared_->depth_blocks()),
      etc_blocks_(info_.codec == Codec::etc2_eac),
      pyramid_(&prepared_->pyramid()) {}

CpuRenderer::CpuRenderer(CpuRenderer&&) noexcept = default;
CpuRenderer& CpuRenderer::operator=(CpuRenderer&&) noexcept = default;
CpuRenderer::~CpuRenderer() = default;

expected<CpuRenderer, Error> CpuRenderer::create(const LightFieldFile& lf,
                                                 RenderSettings settings) {
  auto prepared = PreparedLightField::create(lf, settings, maps_needed(settings));
  if (!prepared) {
    return unexpected(prepared.error());
  }
  return create(std::move(*prepared));
}

expected<CpuRenderer, Error> CpuRenderer::create(
    std::shared_ptr<const PreparedLightField> prepared) {
  if (!prepared || !(prepared->has_colour() || prepared->blocks())) {
    return unexpected(Error::invalid_argument);
  }
  CpuRenderer r(std::move(prepared));
  r.res_ = r.info_.resolution;
  const detail::RayCastGeometry& g = r.prepared_->geometry();
  r.depth_scale_ = g.depth_scale;
  r.tolerance_ = g.tolerance;
  r.texels_per_q_ = g.texels_per_q;
  r.half_res_ = g.half_res;
  r.codes_per_metre_ = 1.0f / r.depth_scale_;
  r.box_min_ = g.box_min;
  r.box_max_ = g.box_max;
  r.cameras_.reserve(r.info_.cameras);
  for (const CameraFrame& f : g.cameras) {
    r.cameras_.push_back({f.position, f.to_camera});
  }
  if (r.settings_.threads > 1) {
    auto pool = WorkerPool::create(r.settings_.threads, "lfr-render");
    if (!pool) {
      return unexpected(Error::no_threads);
    }
    r.pool_ = std::move(*pool);
  }
  if (r.settings_.warp) {
    r.warp_ = std::make_unique<detail::CpuWarp>(*r.prepared_, r.settings_.threads);
  }
  return r;
}

template <class F>
float CpuRenderer::with_maps(std::uint32_t cam, F&& f) const noexcept {
  if (depth_ != nullptr) {
    return f(decoded_maps(depth_, colour_, res_, cam));
  }
  if (etc_blocks_) {
    return f(block_maps<EtcMaps>(depth_blocks_, colour_blocks_, res_, cam));
  }
  return f(block_maps<BlockMaps>(depth_blocks_, colour_blocks_, res_, cam));
}

float CpuRenderer::depth_at(std::uint32_t cam, const glm::vec2& texel) const noexcept {
  float sum = 0.0f;
  const float weight = with_maps(
      cam, [&](const auto& maps) noexcept { return depth_code_sum(maps, res_, texel, sum); });
  // Less than half the bilinear footprint on the object: outside its silhouette (the
  // silhouette then sits where the map's coverage crosses one half, as in the acquisition).
  if (weight < 0.5f) {
    return kInfinity;
  }
  return info_.depth_near + (sum / weight) * depth_scale_;
}

glm::vec3 CpuRenderer::colour_at(std::uint32_t cam, const glm::vec2& texel) const noexcept {
  const auto [fx, fy, ax, ay] = footprint_of(texel);
  const int last = static_cast<int>(res_) - 1;
  const auto at = [last](int t) { return static_cast<std::uint32_t>(std::clamp(t, 0, last)); };
  const std::uint32_t x0 = at(fx);
  const std::uint32_t x1 = at(fx + 1);
  const std::uint32_t y0 = at(fy);
  const std::uint32_t y1 = at(fy + 1);
  std::array<glm::vec3, 4> q{};
  with_maps(cam, [&](const auto& maps) noexcept {
    q = {maps.rgb(x0, y0), maps.rgb(x1, y0), maps.rgb(x0, y1), maps.rgb(x1, y1)};
    return 0.0f;
  });
  const glm::vec3 c =
      (1.0f - ay) * ((1.0f - ax) * q[0] + ax * q[1]) + ay * ((1.0f - ax) * q[2] + ax * q[3]);
  return c * (1.0f / 255.0f);
}

// With local = R (x - c) and l = |x - c|, the unit direction is local / l and the map's disk
// coordinate q = d.xy / (1 + d.z) = local.xy / (l + local.z): one division, no normalisation.
CpuRenderer::Projection CpuRenderer::project(std::uint32_t cam, const glm::vec3& x) const noexcept {
  const Camera& c = cameras_[cam];
  const glm::vec3 v = x - c.position;
  const glm::vec3 local = c.to_camera * v;
  Projection p{};
  p.distance = glm::length(v);
  p.covered = local.z >= map_.cos_max_angle() * p.distance;
  const float s = texels_per_q_ / (p.distance + local.z);
  p.texel = glm::vec2(half_res_ + s * local.x, half_res_ + s * local.y);
  return p;
}

// The camera's bilinear depth (as depth_at) and colour at x's projection, in one walk over the
// footprint. Background texels are left out of the colour: they would darken the silhouettes.
CpuRenderer::Sample CpuRenderer::probe(std::uint32_t cam, const glm::vec3& x) const noexcept {
  const Projection p = project(cam, x);
  Sample s{kInfinity, p.distance, p.texel, p.covered, false, glm::vec3(0.0f)};
  if (!p.covered) {
    return s;
  }
  float code = 0.0f;
  glm::vec3 sum(0.0f);
  const float weight = with_maps(cam, [&](const auto& maps) noexcept {
    return depth_and_colour_sums(maps, res_, p.texel, code, sum);
  });
  if (weight >= 0.5f) {
    s.depth = info_.depth_near + (code / weight) * depth_scale_;
  }
  if (weight > 1e-6f) {
    s.coloured = true;
    s.colour = sum / (weight * 255.0f);
  }
  return s;
}

CpuRenderer::Hit CpuRenderer::shade(const SphericalHit& cams, const glm::vec3& x, bool check_depth,
                                    const Sample* probed) const noexcept {
  const float discard = settings_.tolerance * settings_.discard_factor * info_.object_radius;
  Hit h{glm::vec3(0.0f), x, false};
  float total = 0.0f;
  for (std::size_t k = 0; k < 3; ++k) {
    const float w = cams.weights[k];
    if (w <= 0.0f) {
      continue;
    }
    const Sample s = probed != nullptr ? probed[k] : probe(cams.vertices[k], x);
    if (!s.covered || (check_depth && !(std::abs(s.depth - s.distance) <= discard))) {
      continue;  // this camera sees another surface here (occlusion, silhouette)
    }
    if (!s.coloured) {
      continue;
    }
    h.colour += w * s.colour;
    total += w;
  }
  if (total > 0.0f) {
    h.colour /= total;
    h.found = true;
  }
  return h;
}

bool CpuRenderer::agrees(std::uint32_t cam, const Projection& p) const noexcept {
  return p.covered && std::abs(depth_at(cam, p.texel) - p.distance) <= tolerance_;
}

// How far from ta no sample of the ray can agree with the camera, looking at the stretch
// ta .. tb (projected to a and b): +inf when no sample in it can, ta when nothing is known.
// A sample agrees when the camera's bilinear depth D there is within the tolerance of its
// distance r, and D is a weighted mean of the object texels around the sample's projection,
// so it lies in their [min, max]. The stretch's projection into the map is an arc of a
// circle (the map is a stereographic projection, which takes the line's great circle to a
// circle of radius at least texels_per_q_), so it stays within the sagitta C^2 / (4 rho) of
// its chord C; the rectangle around the chord widened by that and the bilinear footprint
// holds every texel the samples can read. r over the stretch lies between the ray's nearest
// approach to the camera (clamped to the stretch) and the farther end, and grows by at most
// the distance travelled: samples before ta + (min D - tolerance - r(ta)) are still in front
// of every surface the camera sees there.
float CpuRenderer::clear_until(const RayToCamera& rc, float ta, float tb, const Projection& a,
                               const Projection& b) const noexcept {
  if (!a.covered || !b.covered) {
    return ta;  // rare (a stretch at the cone's edge): sample it
  }
  const float chord = glm::length(a.texel - b.texel);
  if (chord > texels_per_q_) {
    return ta;
  }
  const float margin = chord * chord / (4.0f * texels_per_q_) + 0.5f;
  const glm::vec2 lo = glm::min(a.texel, b.texel) - margin;
  const glm::vec2 hi = glm::max(a.texel, b.texel) + margin;
  const DepthPyramid::Range range = pyramid_->bounds(
      rc.cam, static_cast<int>(std::floor(lo.x)), static_cast<int>(std::floor(lo.y)),
      static_cast<int>(std::floor(hi.x)), static_cast<int>(std::floor(hi.y)));
  if (range.empty()) {
    return kInfinity;  // every sample sees nothing: infinite depth
  }
  const float d_min =
      info_.depth_near + (static_cast<float>(range.min) - kCodeSlack) * depth_scale_;
  const float d_max =
      info_.depth_near + (static_cast<float>(range.max) + kCodeSlack) * depth_scale_;
  const float off = std::clamp(rc.t_nearest, ta, tb) - rc.t_nearest;
  const float r_min = std::sqrt(rc.nearest2 + off * off);
  const float r_max = std::max(a.distance, b.distance);
  if (d_max < r_min - tolerance_ || d_min > r_max + tolerance_) {
    return kInfinity;
  }
  // The first agreement usually sits right at this bound (the camera looks along the ray,
  // so r grows at nearly one metre per metre): a sixteenth of a step keeps rounding from
  // pushing the bound past it.
  return ta + std::max(d_min - tolerance_ - a.distance - rc.margin, 0.0f);
}

// The first sample in [begin, end) where camera `cam` agrees, or `end`. Stretches [i, i + n]
// share their ends, so a test that skips projects one new point.
std::uint32_t CpuRenderer::first_agreement(std::uint32_t cam, const Ray& ray, std::uint32_t begin,
                                           std::uint32_t end) const noexcept {
  const glm::vec3 oc = cameras_[cam].position - ray.origin;
  const float t_nearest = glm::dot(oc, ray.direction);
  const RayToCamera rc{cam, t_nearest, std::max(glm::dot(oc, oc) - t_nearest * t_nearest, 0.0f),
                       ray.step / 16.0f};
  std::uint32_t i = begin;
  std::uint32_t n = kLongestStretch;
  Projection start = project(cam, ray.point(i));
  while (i < end) {
    n = std::min(n, end - i);
    const Projection stop = project(cam, ray.point(i + n));
    const float t_clear = clear_until(rc, ray.t(i), ray.t(i + n), start, stop);
    if (t_clear == kInfinity) {
      i += n;
      start = stop;
      n = std::min(2 * n, kLongestStretch);
      continue;
    }
    // The first sample not proven clear.
    const float ahead = static_cast<float>(i) + std::ceil((t_clear - ray.t(i)) / ray.step);
    if (ahead > static_cast<float>(i)) {
      i = std::min(static_cast<std::uint32_t>(ahead), i + n);
      if (i >= end) {
        break;
      }
      start = project(cam, ray.point(i));
      continue;
    }
    // Nothing proven clear at the stretch's start: a surface is near. Sample the next few.
    const std::uint32_t m = std::min(kShortestStretch, end - i);
    if (agrees(cam, start)) {
      return i;
    }
    for (std::uint32_t j = i + 1; j < i + m; ++j) {
      if (agrees(cam, project(cam, ray.point(j)))) {
        return j;
      }
    }
    i += m;
    start = project(cam, ray.point(i));
    n = 2 * kShortestStretch;
  }
  return end;
}

CpuRenderer::Hit CpuRenderer::trace(const glm::vec3& o, const glm::vec3& d, RenderMode mode,
                                    float t_from) const noexcept {
  const Hit miss{glm::vec3(0.0f), glm::vec3(0.0f), false};
  // The ray's span inside the object's bounding sphere.
  const glm::vec3 oc = o - info_.centre;
  const float b = glm::dot(oc, d);
  const float oc2 = glm::dot(oc, oc);
  const float disc = b * b - (oc2 - info_.object_radius * info_.object_radius);
  if (disc <= 0.0f) {
    return miss;
  }
  const float root = std::sqrt(disc);
  const float t_exit = -b + root;
  if (t_exit <= 0.0f) {
    return miss;
  }
  const float t_enter = std::max(-b - root, 0.0f);
  // The cameras: the camera-sphere triangle where the ray's line enters the camera sphere.
  const float disc_cam = b * b - (oc2 - info_.camera_radius * info_.camera_radius);
  const float t_cam = -b - std::sqrt(std::max(disc_cam, 0.0f));
  const SphericalHit cams = sphere_->locate(oc + t_cam * d);

  if (mode == RenderMode::naive) {
    return shade(cams, o + t_enter * d, false);
  }
  const float step = settings_.step * info_.object_radius;
  Ray ray{o,    d,      t_enter,
          step, t_exit, static_cast<std::uint32_t>(std::ceil((t_exit - t_enter) / step))};
  // Samples outside the object's box cannot agree: start at the box, stop after it.
  float box_in = std::max(t_enter, t_from);
  float box_out = t_exit;
  if (!detail::clip_to_box(o, d, box_min_, box_max_, box_in, box_out)) {
    return miss;
  }
  const auto box_first =
      static_cast<std::uint32_t>(std::max(std::floor((box_in - t_enter) / step), 0.0f));
  const auto box_last = std::min(
      static_cast<std::uint32_t>(std::max(std::ceil((box_out - t_enter) / step), 0.0f)), ray.last);
  if (mode == RenderMode::paper) {
    // The first sample where one camera sees the surface within the tolerance.
    for (std::uint32_t i = box_first; i <= box_last; ++i) {
      const glm::vec3 x = ray.point(i);
      for (std::size_t k = 0; k < 3; ++k) {
        if (cams.weights[k] > 0.0f && agrees(cams.vertices[k], project(cams.vertices[k], x))) {
          const Hit h = shade(cams, x, true);
          if (h.found) {
            return h;
          }
          break;
        }
      }
    }
    return miss;
  }
  // fast: the same first sample, as the earliest of each camera's first agreement.
  std::uint32_t begin = box_first;
  while (begin <= box_last) {
    std::uint32_t first = box_last + 1;
    for (std::size_t k = 0; k < 3; ++k) {
      if (cams.weights[k] > 0.0f) {
        first = first_agreement(cams.vertices[k], ray, begin, first);
      }
    }
    if (first > box_last) {
      break;
    }
    const Hit h = shade(cams, ray.point(first), true);
    if (h.found) {
      return h;
    }
    begin = first + 1;
  }
  return miss;
}

expected<void, Error> CpuRenderer::render(const Intrinsics& k, const Pose& pose, RenderMode mode,
                                          const ViewBuffers& out) const noexcept {
  const std::size_t n = k.pixels();
  if (!k.valid() || (!out.rgb.empty() && out.rgb.size() != n * 3) ||
      (!out.depth.empty() && out.depth.size() != n) ||
      (!out.mask.empty() && out.mask.size() != n)) {
    return unexpected(Error::invalid_argument);
  }
  if (mode == RenderMode::warp) {
    if (!warp_) {
      return unexpected(Error::unsupported_mode);
    }
    warp_->render(*this, k, pose, out, pool_.get());
    return {};
  }
  if (pool_) {
    // Task i renders the rows i, i + lanes, ...: interleaved rows share the work evenly
    // whatever the object covers, and every row is rendered the same on any lane.
    const auto lanes = static_cast<std::uint32_t>(pool_->lanes());
    auto rows = [&](std::size_t first, std::size_t) noexcept {
      render_rows(k, pose, mode, out, static_cast<std::uint32_t>(first), lanes);
    };
    pool_->run(lanes, rows);
  } else {
    render_rows(k, pose, mode, out, 0, 1);
  }
  return {};
}

void CpuRenderer::render_rows(const Intrinsics& k, const Pose& pose, RenderMode mode,
                              const ViewBuffers& out, std::uint32_t first,
                              std::uint32_t stride) const noexcept {
  const glm::mat3 to_model = glm::transpose(pose.rotation);
  const glm::vec3 origin = pose.camera_centre();
  for (std::uint32_t y = first; y < k.height; y += stride) {
    for (std::uint32_t x = 0; x < k.width; ++x) {
      const std::size_t i = std::size_t{y} * k.width + x;
      const glm::vec3 d_cam((static_cast<float>(x) + 0.5f - k.cx) / k.fx,
                            (static_cast<float>(y) + 0.5f - k.cy) / k.fy, 1.0f);
      const glm::vec3 d = glm::normalize(to_model * d_cam);
      const Hit h = trace(origin, d, mode);
      if (!out.rgb.empty()) {
        out.rgb[i * 3 + 0] = detail::to_u8(h.colour.r);
        out.rgb[i * 3 + 1] = detail::to_u8(h.colour.g);
        out.rgb[i * 3 + 2] = detail::to_u8(h.colour.b);
      }
      if (!out.depth.empty()) {
        out.depth[i] = h.found ? (pose.rotation * h.point + pose.translation).z : 0.0f;
      }
      if (!out.mask.empty()) {
        out.mask[i] = h.found ? 255 : 0;
      }
    }
  }
}

}  // namespace lfr::lf
