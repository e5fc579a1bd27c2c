#include "render/cpu_warp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "lfr/lf/render/depth_pyramid.hpp"
#include "lfr/lf/storage/codec.hpp"
#include "lfr/platform/float4.hpp"
#include "render/colour_byte.hpp"
#include "render/ray_cast_geometry.hpp"

namespace lfr::lf::detail {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
// Texel spacing, in view pixels, that the level of detail aims at: the coarsest level whose
// texels fall at most this far apart (at the object's centre) is warped.
constexpr float kTargetSpacing = 1.0f;
// A splat reaches at most this far (pixels): neighbours farther apart are on different
// surfaces however close their depths look.
constexpr float kLargestSplat = 8.0f;
// Neighbouring texels whose depths differ by more than this slope (depth per lateral
// distance, about 72 degrees) are across an edge, not on one surface.
constexpr float kSteepestSlope = 3.0f;
// Samples within this many discard distances of a layer's nearest are that layer: a slanted
// surface's samples spread in depth across a pixel, and the shading finds the exact depth.
constexpr float kLayerDepth = 4.0f;
// How far (discard distances) a warped depth may be moved onto a camera's surface.
constexpr float kLargestCorrection = 10.0f;
// Nearest view depth a texel may have (metres): nothing behind or at the camera is drawn.
constexpr float kNearest = 1e-4f;
// Texels per side of the blocks the warp culls as a whole (at least: a row has at most 64).
constexpr std::uint32_t kCullBlock = 8;
// What makes a camera's surface at a pixel interior (resolve_interior): the share of its splat
// weight there from texels inside their surface.
constexpr float kInteriorShare = 0.5f;
// Smallest barycentric weight at which a direction is taken to be inside the last pixel's
// triangle without asking the icosphere (its own test allows for rounding on the edges).
constexpr float kClearlyInside = 1e-4f;

}  // namespace

const CpuWarp::Layer CpuWarp::kEmptyLayer{kInfinity, 0.0f, 0.0f};

CpuWarp::CpuWarp(const PreparedLightField& lf, std::size_t lanes)
    : lf_(&lf),
      cameras_(lf.geometry().cameras),
      depth_near_(lf.info().depth_near),
      depth_scale_(lf.geometry().depth_scale),
      tolerance_(lf.geometry().tolerance),
      discard_(lf.geometry().discard),
      interior_(lf.settings().warp_interior),
      box_min_(lf.geometry().box_min),
      box_max_(lf.geometry().box_max),
      pixels_(kBandPixels),
      slots_(3 * kBandPixels),
      used_(lf.info().cameras, 0),
      rects_(lf.info().cameras),
      levels_(lf.info().cameras, 0),
      memory_(std::max<std::size_t>(lanes, 1)),
      cache_(lf, std::max<std::size_t>(lanes, 1)) {
  involved_.reserve(lf.info().cameras);
  keys_.resize(cache_.slots());
  const std::size_t res = lf.info().resolution;
  for (RowMemory& m : memory_) {
    for (ProjectedRow& r : m.rows) {
      r.u.resize(res + 1);
      r.v.resize(res + 1);
      r.dist.resize(res + 1);
      r.row.resize(res + 1);
    }
    for (auto* v : {&m.z, &m.step, &m.jump, &m.radius}) {
      v->resize(res);
    }
  }
}

// The view rectangle the object's box projects into, a splat wider; the whole view when the
// box reaches behind the camera. False when it misses the view.
bool CpuWarp::object_rect(const Intrinsics& k, const Pose& pose, Band& rect) const noexcept {
  if (box_min_.x > box_max_.x) {
    return false;
  }
  float u0 = kInfinity;
  float v0 = kInfinity;
  float u1 = -kInfinity;
  float v1 = -kInfinity;
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 corner((c & 1) != 0 ? box_max_.x : box_min_.x,
                           (c & 2) != 0 ? box_max_.y : box_min_.y,
                           (c & 4) != 0 ? box_max_.z : box_min_.z);
    const glm::vec3 x = pose.rotation * corner + pose.translation;
    if (x.z <= kNearest) {
      rect = {0, 0, k.width, k.height};
      return true;
    }
    const float u = k.fx * x.x / x.z + k.cx;
    const float v = k.fy * x.y / x.z + k.cy;
    u0 = std::min(u0, u);
    v0 = std::min(v0, v);
    u1 = std::max(u1, u);
    v1 = std::max(v1, v);
  }
  const auto clip = [](float a, std::uint32_t n) {
    return static_cast<std::uint32_t>(std::clamp(a, 0.0f, static_cast<float>(n)));
  };
  rect = {clip(std::floor(u0 - 1.0f), k.width), clip(std::floor(v0 - 1.0f), k.height),
          clip(std::ceil(u1 + 1.0f), k.width), clip(std::ceil(v1 + 1.0f), k.height)};
  return rect.x0 < rect.x1 && rect.y0 < rect.y1;
}

std::uint32_t CpuWarp::level_for(const Intrinsics& k, const Pose& pose,
                                 std::uint32_t cam) const noexcept {
  const WarpLevels& levels = lf_->warp_levels();
  const LightFieldInfo& info = lf_->info();
  const float z_centre = (pose.rotation * info.centre + pose.translation).z;
  if (z_centre <= info.object_radius) {
    return 0;  // the view is at or inside the object: finest
  }
  // A level-l texel at the map's centre spans levels.texels(l) angle; seen from the view at
  // the object's distance it spans angle * distance-from-the-camera * focal / z pixels.
  const float to_pixels =
      glm::length(cameras_[cam].position - info.centre) * std::max(k.fx, k.fy) / z_centre;
  std::uint32_t level = 0;
  while (level + 1 < levels.level_count()) {
    const auto texels = levels.texels(level + 1);
    const std::uint32_t r = levels.resolution(level + 1);
    const float angle = texels[std::size_t{r / 2} * r + r / 2].angle;
    if (angle * to_pixels > kTargetSpacing) {
      break;
    }
    ++level;
  }
  return level;
}

void CpuWarp::locate_rows(const View& view, std::uint32_t first, std::uint32_t stride) noexcept {
  const Intrinsics& k = *view.k;
  const Pose& pose = *view.pose;
  const LightFieldInfo& info = lf_->info();
  const Icosphere& sphere = lf_->sphere();
  const glm::mat3 to_model = glm::transpose(pose.rotation);
  const glm::vec3 o = pose.camera_centre();
  const glm::vec3 oc = o - info.centre;
  const float oc2 = glm::dot(oc, oc);
  const float r2 = info.object_radius * info.object_radius;
  const float rc2 = info.camera_radius * info.camera_radius;
  const Band& b = view.band;
  const std::uint32_t w = b.width();
  std::uint32_t last_triangle = 0;
  bool have_last = false;
  for (std::uint32_t y = b.y0 + first; y < b.y1; y += stride) {
    for (std::uint32_t x = b.x0; x < b.x1; ++x) {
      const std::size_t i = std::size_t{y - b.y0} * w + (x - b.x0);
      Pixel& px = pixels_[i];
      px.cams[0] = kNoCamera;
      for (std::size_t s = 0; s < 3; ++s) {
        slots_[i * 3 + s] = {kEmptyLayer, kEmptyLayer, 0.0f, 0.0f, 0.0f};
      }
      const glm::vec3 d =
          glm::normalize(to_model * glm::vec3((static_cast<float>(x) + 0.5f - k.cx) / k.fx,
                                              (static_cast<float>(y) + 0.5f - k.cy) / k.fy, 1.0f));
      // The ray's span in the object's bounding sphere, then in its box.
      const float bd = glm::dot(oc, d);
      const float disc = bd * bd - (oc2 - r2);
      if (disc <= 0.0f || -bd + std::sqrt(disc) <= 0.0f) {
        continue;
      }
      float t_in = 0.0f;
      float t_out = kInfinity;
      if (!clip_to_box(o, d, box_min_, box_max_, t_in, t_out)) {
        continue;
      }
      // The triangle where the ray's line enters the camera sphere; the last pixel's usually.
      const float t_cam = -bd - std::sqrt(std::max(bd * bd - (oc2 - rc2), 0.0f));
      const glm::vec3 p = oc + t_cam * d;
      bool reused = false;
      if (have_last) {
        const auto n = sphere.edge_normals(last_triangle);
        const float w0 = glm::dot(p, n[0]);
        const float w1 = glm::dot(p, n[1]);
        const float w2 = glm::dot(p, n[2]);
        const float sum = w0 + w1 + w2;
        // Clearly inside (not on an edge, where locate() might pick the neighbour): the same
        // answer locate() gives, whichever pixel a thread rendered before.
        if (sum > 0.0f && std::min({w0, w1, w2}) > kClearlyInside * sum) {
          const float inv = 1.0f / sum;
          const auto& v = sphere.triangles()[last_triangle].v;
          px.cams = {static_cast<std::uint16_t>(v[0]), static_cast<std::uint16_t>(v[1]),
                     static_cast<std::uint16_t>(v[2])};
          px.weights = {w0 * inv, w1 * inv, w2 * inv};
          reused = true;
        }
      }
      if (!reused) {
        const SphericalHit h = sphere.locate(p);
        last_triangle = h.triangle;
        have_last = true;
        px.cams = {static_cast<std::uint16_t>(h.vertices[0]),
                   static_cast<std::uint16_t>(h.vertices[1]),
                   static_cast<std::uint16_t>(h.vertices[2])};
        px.weights = h.weights;
      }
    }
  }
}

void CpuWarp::splat(const View& view, std::uint16_t cam, const Rect& rect, float u, float v,
                    float radius, float z, float tx, float ty, bool interior) noexcept {
  const std::uint32_t w = view.band.width();
  // Pixels whose centres (i + 0.5) lie within `radius` of (u, v), in the camera's rectangle.
  const float x_lo = std::max(std::ceil(u - radius - 0.5f), static_cast<float>(rect.x0));
  const float x_hi = std::min(std::floor(u + radius - 0.5f), static_cast<float>(rect.x1));
  const float y_lo = std::max(std::ceil(v - radius - 0.5f), static_cast<float>(rect.y0));
  const float y_hi = std::min(std::floor(v + radius - 0.5f), static_cast<float>(rect.y1));
  if (x_lo > x_hi || y_lo > y_hi) {
    return;
  }
  const auto x0 = static_cast<std::uint32_t>(x_lo);
  const auto x1 = static_cast<std::uint32_t>(x_hi);
  const auto y0 = static_cast<std::uint32_t>(y_lo);
  const auto y1 = static_cast<std::uint32_t>(y_hi);
  const float inv_r = 1.0f / radius;
  const float apart = kLayerDepth * discard_;
  for (std::uint32_t py = y0; py <= y1; ++py) {
    const float wy = 1.0f - std::abs(static_cast<float>(py) + 0.5f - v) * inv_r;
    for (std::uint32_t px = x0; px <= x1; ++px) {
      const std::size_t i = std::size_t{py} * w + px;
      const Pixel& p = pixels_[i];
      if (p.cams[0] == kNoCamera) {
        continue;  // the pixel's ray misses the object
      }
      std::size_t s = 0;
      while (s < 3 && p.cams[s] != cam) {
        ++s;
      }
      if (s == 3) {
        continue;  // the pixel does not use this camera
      }
      const float wt = wy * (1.0f - std::abs(static_cast<float>(px) + 0.5f - u) * inv_r);
      Slot& slot = slots_[i * 3 + s];
      const Layer fresh{z, wt * z, wt};
      if (z < slot.front.z_front - apart) {
        slot.back = slot.front;  // a nearer surface: the front one goes behind it
        slot.front = fresh;
        slot.at_x = wt * tx;
        slot.at_y = wt * ty;
        slot.at_w = interior ? wt : 0.0f;
      } else if (z <= slot.front.z_front + apart) {
        slot.front.z_front = std::min(slot.front.z_front, z);
        slot.front.z_sum += wt * z;
        slot.front.w_sum += wt;
        slot.at_x += wt * tx;
        slot.at_y += wt * ty;
        slot.at_w += interior ? wt : 0.0f;
      } else if (z < slot.back.z_front - apart) {
        slot.back = fresh;
      } else if (z <= slot.back.z_front + apart) {
        slot.back.z_front = std::min(slot.back.z_front, z);
        slot.back.z_sum += wt * z;
        slot.back.w_sum += wt;
      }
    }
  }
}

WarpLevels::Rect CpuWarp::texel_bounds(const View& view, std::uint16_t cam,
                                       std::uint32_t level) const noexcept {
  const WarpLevels& levels = lf_->warp_levels();
  const std::uint32_t res = levels.resolution(level);
  const WarpLevels::Rect whole{0, 0, res, res};
  const LightFieldInfo& info = lf_->info();
  const Intrinsics& k = *view.k;
  const Pose& pose = *view.pose;
  // Every surface point lies in the object's bounding sphere, so between these view depths.
  const float z_centre = (pose.rotation * info.centre + pose.translation).z;
  const float z_lo = z_centre - info.object_radius;
  const float z_hi = z_centre + info.object_radius;
  if (z_lo <= kNearest) {
    return whole;  // the view reaches into the object: every texel may show
  }
  const Rect& r = rects_[cam];
  const CameraFrame& c = cameras_[cam];
  const glm::mat3 to_model = glm::transpose(pose.rotation);
  const float per_q = 0.5f * lf_->map().scale() * static_cast<float>(res);
  const float half = 0.5f * static_cast<float>(res);
  glm::vec2 lo(std::numeric_limits<float>::infinity());
  glm::vec2 hi(-std::numeric_limits<float>::infinity());
  // The corners of the frustum slice through the rectangle's pixels, in the camera's map.
  for (int corner = 0; corner < 8; ++corner) {
    const float px = static_cast<float>(view.band.x0 + ((corner & 1) != 0 ? r.x1 + 1u : r.x0));
    const float py = static_cast<float>(view.band.y0 + ((corner & 2) != 0 ? r.y1 + 1u : r.y0));
    const float z = (corner & 4) != 0 ? z_hi : z_lo;
    const glm::vec3 x_view((px - k.cx) / k.fx * z, (py - k.cy) / k.fy * z, z);
    const glm::vec3 local = c.to_camera * (to_model * (x_view - pose.translation) - c.position);
    const float l = glm::length(local);
    if (l + local.z <= 1e-6f * l) {
      return whole;  // a corner behind the camera: no bound
    }
    const glm::vec2 t = half + (per_q / (l + local.z)) * glm::vec2(local.x, local.y);
    lo = glm::min(lo, t);
    hi = glm::max(hi, t);
  }
  // The slice's edges are arcs in the map (circles of radius >= per_q): their sagitta, and a
  // splat's reach of a few texels.
  const glm::vec2 span = hi - lo;
  const float margin = glm::dot(span, span) / (4.0f * per_q) + 3.0f;
  // Half-open and inside the map (clamped as floats: a bound far outside fits no int).
  const auto resf = static_cast<float>(res);
  const auto first = [resf](float lo_edge) {
    return static_cast<std::uint32_t>(std::clamp(std::floor(lo_edge), 0.0f, resf));
  };
  const auto past = [resf](float hi_edge, std::uint32_t from) {
    return static_cast<std::uint32_t>(
        std::clamp(std::ceil(hi_edge) + 1.0f, static_cast<float>(from), resf));
  };
  const std::uint32_t x0 = first(lo.x - margin);
  const std::uint32_t y0 = first(lo.y - margin);
  return {x0, y0, past(hi.x + margin, x0), past(hi.y + margin, y0)};
}

void CpuWarp::warp_camera(const View& view, const WarpDepthCache::Key& key,
                          const WarpDepthCache::Map& map, RowMemory& memory) noexcept {
  const Intrinsics& k = *view.k;
  const Pose& pose = *view.pose;
  const WarpLevels& levels = lf_->warp_levels();
  const std::uint16_t cam = key.cam;
  const std::uint32_t level = key.level;
  const std::uint32_t res = levels.resolution(level);
  const auto texels = levels.texels(level);
  const CameraFrame& c = cameras_[cam];
  const Rect& rect = rects_[cam];
  // The texels that can land in the rectangle (what the map holds).
  const auto tx0 = static_cast<int>(key.rect.x0);
  const auto ty0 = static_cast<int>(key.rect.y0);
  const int tx1 = static_cast<int>(key.rect.x1) - 1;
  const int ty1 = static_cast<int>(key.rect.y1) - 1;
  // View point of a camera-local point p: pose (c + C^T p) = o + M p.
  const glm::mat3 m = pose.rotation * glm::transpose(c.to_camera);
  const glm::vec3 o = pose.rotation * c.position + pose.translation;
  const float cx = k.cx - static_cast<float>(view.band.x0);
  const float cy = k.cy - static_cast<float>(view.band.y0);
  const float focal = std::max(k.fx, k.fy);
  const float u_lo = static_cast<float>(rect.x0) - kLargestSplat;
  const float u_hi = static_cast<float>(rect.x1) + 1.0f + kLargestSplat;
  const float v_lo = static_cast<float>(rect.y0) - kLargestSplat;
  const float v_hi = static_cast<float>(rect.y1) + 1.0f + kLargestSplat;
  for (ProjectedRow& r : memory.rows) {
    std::fill_n(r.row.begin(), res + 1, -2);
  }
  // Blocks of block x block texels, culled as a whole where none of their points can land in
  // the rectangle (bit b of `lands`: block column b of the current block row may).
  const int block = static_cast<int>(std::max<std::uint32_t>(kCullBlock, (res + 63) / 64));
  const glm::vec4 bounds(u_lo, u_hi, v_lo, v_hi);
  std::uint64_t lands = 0;
  int block_row = -1;
  RowProjection rp{nullptr, nullptr, o, m, k.fx, k.fy, cx, cy, focal};
  for (int y = ty0; y <= ty1; ++y) {
    if (y / block != block_row) {
      block_row = y / block;
      lands = blocks_landing(view, cam, level, block, block_row, tx0 / block, tx1 / block, o, m,
                             bounds);
    }
    ProjectedRow& cur = memory.rows[static_cast<std::size_t>(y) & 1u];
    const ProjectedRow& prev = memory.rows[(static_cast<std::size_t>(y) & 1u) ^ 1u];
    const std::size_t row_start = static_cast<std::size_t>(y) * res;
    rp.depth = map.depth + row_start;
    rp.texels = texels.data() + row_start;
    const WarpLevels::Span span = map.rows[static_cast<std::size_t>(y)];
    const int first = std::max(static_cast<int>(span.first), tx0);
    const int last = std::min(static_cast<int>(span.last), tx1 + 1);
    // Runs of the blocks that may land where they are used (a texel beside a culled block has
    // no neighbour there: the culled texels are not projected).
    for (int x = first; x < last;) {
      if (((lands >> static_cast<unsigned>(x / block)) & 1u) == 0) {
        x = (x / block + 1) * block;
        continue;
      }
      int end = (x / block + 1) * block;
      while (end < last && ((lands >> static_cast<unsigned>(end / block)) & 1u) != 0) {
        end += block;
      }
      end = std::min(end, last);
      project_texels(rp, y, x, end, cur, memory);
      reach_texels(y, x, end, cur, prev, memory);
      for (int t = x; t < end; ++t) {
        const auto i = static_cast<std::size_t>(t);
        if (cur.row[i + 1] != y) {
          continue;  // empty, or behind the view
        }
        const float u = cur.u[i + 1];
        const float v = cur.v[i + 1];
        if (u < u_lo || u > u_hi || v < v_lo || v > v_hi) {
          continue;  // lands outside the pixels that use this camera
        }
        // Interior: its four neighbours (inside what the map holds) on its surface.
        const std::uint16_t* d = rp.depth + i;
        const float apart = memory.jump[i] / depth_scale_;
        const auto near = [&](std::uint16_t n) {
          return n != kDepthEmpty &&
                 std::abs(static_cast<float>(n) - static_cast<float>(d[0])) <= apart;
        };
        const bool interior = t > tx0 && t < tx1 && y > ty0 && y < ty1 && near(d[-1]) &&
                              near(d[1]) && near(d[-static_cast<std::ptrdiff_t>(res)]) &&
                              near(d[res]);
        splat(view, cam, rect, u, v, memory.radius[i], memory.z[i], static_cast<float>(t),
              static_cast<float>(y), interior);
      }
      x = end;
    }
  }
}

// One texel's projection: where it lands, at what view depth, its footprint there.
void CpuWarp::project_texel(const RowProjection& rp, std::int32_t y, int x, ProjectedRow& cur,
                            RowMemory& memory) const noexcept {
  const auto i = static_cast<std::size_t>(x);
  const std::uint16_t code = rp.depth[i];
  const float dist = depth_near_ + static_cast<float>(code) * depth_scale_;
  const WarpLevels::Texel& tx = rp.texels[i];
  const glm::vec3 p = rp.o + rp.m * (dist * tx.direction);
  const bool seen = code != kDepthEmpty && p.z > kNearest;
  const float inv_z = 1.0f / (seen ? p.z : 1.0f);  // what is not seen is not used
  cur.u[i + 1] = rp.fx * p.x * inv_z + rp.cx;
  cur.v[i + 1] = rp.fy * p.y * inv_z + rp.cy;
  cur.dist[i + 1] = dist;
  cur.row[i + 1] = seen ? y : -2;
  memory.z[i] = p.z;
  memory.step[i] = tx.angle * dist * rp.focal * inv_z;
  memory.jump[i] = kSteepestSlope * dist * tx.angle + tolerance_;
}

// project_texel() four texels a step: the same arithmetic in the same order, lane by lane.
void CpuWarp::project_texels(const RowProjection& rp, std::int32_t y, int x0, int x1,
                             ProjectedRow& cur, RowMemory& memory) const noexcept {
  int x = x0;
  const glm::mat3& m = rp.m;
  for (; x + kLanes <= x1; x += kLanes) {
    const auto i = static_cast<std::size_t>(x);
    const std::uint16_t* c = rp.depth + i;
    const WarpLevels::Texel* t = rp.texels + i;
    const i32x4 code{c[0], c[1], c[2], c[3]};
    const f32x4 dist = depth_near_ + __builtin_convertvector(code, f32x4) * depth_scale_;
    const f32x4 dx =
        f32x4{t[0].direction.x, t[1].direction.x, t[2].direction.x, t[3].direction.x} * dist;
    const f32x4 dy =
        f32x4{t[0].direction.y, t[1].direction.y, t[2].direction.y, t[3].direction.y} * dist;
    const f32x4 dz =
        f32x4{t[0].direction.z, t[1].direction.z, t[2].direction.z, t[3].direction.z} * dist;
    const f32x4 angle{t[0].angle, t[1].angle, t[2].angle, t[3].angle};
    // glm's m * v: column by column, then o + it.
    const f32x4 px = rp.o.x + (m[0].x * dx + m[1].x * dy + m[2].x * dz);
    const f32x4 py = rp.o.y + (m[0].y * dx + m[1].y * dy + m[2].y * dz);
    const f32x4 pz = rp.o.z + (m[0].z * dx + m[1].z * dy + m[2].z * dz);
    const i32x4 seen = (code != i32x4{} + kDepthEmpty) & (pz > kNearest);
    const f32x4 inv_z = 1.0f / (seen != 0 ? pz : splat4(1.0f));
    store4(cur.u.data() + i + 1, rp.fx * px * inv_z + rp.cx);
    store4(cur.v.data() + i + 1, rp.fy * py * inv_z + rp.cy);
    store4(cur.dist.data() + i + 1, dist);
    store4(cur.row.data() + i + 1, seen != 0 ? i32x4{} + y : i32x4{} - 2);
    store4(memory.z.data() + i, pz);
    store4(memory.step.data() + i, angle * dist * rp.focal * inv_z);
    store4(memory.jump.data() + i, kSteepestSlope * dist * angle + tolerance_);
  }
  for (; x < x1; ++x) {
    project_texel(rp, y, x, cur, memory);
  }
}

// The splat reaches the neighbours on its surface already drawn (left, above), so the gap to
// each is covered whatever the surface's slant: every point of the cell between this texel and
// its left, upper and upper-left neighbours lies within the longest of the cell's sides and
// diagonals of a corner. A texel seen face on spans `step` pixels: a lone texel, or one where
// the surface turns away and its texels crowd together, still reaches that far.
void CpuWarp::reach_texel(std::int32_t y, int x, const ProjectedRow& cur, const ProjectedRow& prev,
                          RowMemory& memory) const noexcept {
  const auto i = static_cast<std::size_t>(x);
  const float dist = cur.dist[i + 1];
  const float jump = memory.jump[i];
  const float u = cur.u[i + 1];
  const float v = cur.v[i + 1];
  const bool left = cur.row[i] == y && std::abs(dist - cur.dist[i]) <= jump;
  const bool up = prev.row[i + 1] == y - 1 && std::abs(dist - prev.dist[i + 1]) <= jump;
  const glm::vec2 dl = left ? glm::vec2(u - cur.u[i], v - cur.v[i]) : glm::vec2(0.0f);
  const glm::vec2 du = up ? glm::vec2(u - prev.u[i + 1], v - prev.v[i + 1]) : glm::vec2(0.0f);
  const auto chebyshev = [](const glm::vec2& d) { return std::max(std::abs(d.x), std::abs(d.y)); };
  const float reach = std::max(
      {memory.step[i], chebyshev(dl), chebyshev(du), chebyshev(dl + du), chebyshev(dl - du)});
  memory.radius[i] = std::clamp(reach, 1.0f, kLargestSplat);
}

// reach_texel() four texels a step.
void CpuWarp::reach_texels(std::int32_t y, int x0, int x1, const ProjectedRow& cur,
                           const ProjectedRow& prev, RowMemory& memory) const noexcept {
  int x = x0;
  for (; x + kLanes <= x1; x += kLanes) {
    const auto i = static_cast<std::size_t>(x);
    const f32x4 dist = load4(cur.dist.data() + i + 1);
    const f32x4 jump = load4(memory.jump.data() + i);
    const f32x4 u = load4(cur.u.data() + i + 1);
    const f32x4 v = load4(cur.v.data() + i + 1);
    const i32x4 left =
        (load4(cur.row.data() + i) == y) & (abs4(dist - load4(cur.dist.data() + i)) <= jump);
    const i32x4 up = (load4(prev.row.data() + i + 1) == y - 1) &
                     (abs4(dist - load4(prev.dist.data() + i + 1)) <= jump);
    const f32x4 zero{};
    const f32x4 dlx = left != 0 ? u - load4(cur.u.data() + i) : zero;
    const f32x4 dly = left != 0 ? v - load4(cur.v.data() + i) : zero;
    const f32x4 dux = up != 0 ? u - load4(prev.u.data() + i + 1) : zero;
    const f32x4 duy = up != 0 ? v - load4(prev.v.data() + i + 1) : zero;
    const auto chebyshev = [](f32x4 a, f32x4 b) { return max4(abs4(a), abs4(b)); };
    const f32x4 reach =
        max4(max4(max4(load4(memory.step.data() + i), chebyshev(dlx, dly)), chebyshev(dux, duy)),
             max4(chebyshev(dlx + dux, dly + duy), chebyshev(dlx - dux, dly - duy)));
    store4(memory.radius.data() + i, min4(max4(reach, splat4(1.0f)), splat4(kLargestSplat)));
  }
  for (; x < x1; ++x) {
    reach_texel(y, x, cur, prev, memory);
  }
}

// Which blocks of block row `by` (columns bx0 .. bx1) of camera `cam`'s level `level` may
// land in `bounds` (u_lo, u_hi, v_lo, v_hi, view pixels of the band): a block's points lie
// between its corner texels' directions and between the nearest and farthest depth the
// pyramid holds under it, so the projections of those eight points bound where they land
// (a pixel wider for the arcs between the corners).
std::uint64_t CpuWarp::blocks_landing(const View& view, std::uint16_t cam, std::uint32_t level,
                                      int block, int by, int bx0, int bx1, const glm::vec3& o,
                                      const glm::mat3& m, const glm::vec4& bounds) const noexcept {
  const WarpLevels& levels = lf_->warp_levels();
  const DepthPyramid& pyramid = lf_->pyramid();
  const auto res = static_cast<int>(levels.resolution(level));
  const int full = static_cast<int>(lf_->info().resolution);
  const int scale = 1 << level;
  const auto texels = levels.texels(level);
  const Intrinsics& k = *view.k;
  const float cx = k.cx - static_cast<float>(view.band.x0);
  const float cy = k.cy - static_cast<float>(view.band.y0);
  std::uint64_t lands = 0;
  const int y0 = by * block;
  const int y1 = std::min(y0 + block, res) - 1;
  for (int bx = bx0; bx <= bx1; ++bx) {
    const int x0 = bx * block;
    const int x1 = std::min(x0 + block, res) - 1;
    const DepthPyramid::Range r =
        pyramid.bounds(cam, x0 * scale, y0 * scale, std::min((x1 + 1) * scale, full) - 1,
                       std::min((y1 + 1) * scale, full) - 1);
    if (r.empty()) {
      continue;
    }
    const std::array<float, 2> dist{
        depth_near_ + (static_cast<float>(r.min) - 0.5f) * depth_scale_,
        depth_near_ + (static_cast<float>(r.max) + 0.5f) * depth_scale_};
    glm::vec2 lo(kInfinity);
    glm::vec2 hi(-kInfinity);
    bool behind = false;
    for (int corner = 0; corner < 8 && !behind; ++corner) {
      const int tx = (corner & 1) != 0 ? x1 : x0;
      const int ty = (corner & 2) != 0 ? y1 : y0;
      const glm::vec3& dir = texels[static_cast<std::size_t>(ty) * static_cast<std::size_t>(res) +
                                    static_cast<std::size_t>(tx)]
                                 .direction;
      const glm::vec3 p = o + m * (dist[(corner & 4) != 0 ? 1 : 0] * dir);
      if (p.z <= kNearest) {
        behind = true;  // no bound: it may land anywhere
        break;
      }
      const glm::vec2 uv(k.fx * p.x / p.z + cx, k.fy * p.y / p.z + cy);
      lo = glm::min(lo, uv);
      hi = glm::max(hi, uv);
    }
    if (behind || (hi.x + 1.0f >= bounds.x && lo.x - 1.0f <= bounds.y && hi.y + 1.0f >= bounds.z &&
                   lo.y - 1.0f <= bounds.w)) {
      lands |= std::uint64_t{1} << static_cast<unsigned>(bx);
    }
  }
  return lands;
}

// The surfaces a pixel's cameras warped into it, nearest first: candidates for the shading.
std::size_t CpuWarp::candidates(std::size_t i, std::array<float, 6>& z) const noexcept {
  const Pixel& px = pixels_[i];
  std::size_t n = 0;
  for (std::size_t s = 0; s < 3; ++s) {
    if (!(px.weights[s] > 0.0f)) {
      continue;
    }
    for (const Layer* l : {&slots_[i * 3 + s].front, &slots_[i * 3 + s].back}) {
      if (l->w_sum > 0.0f) {
        const float d = l->z_sum / l->w_sum;
        std::size_t j = n++;
        for (; j > 0 && z[j - 1] > d; --j) {
          z[j] = z[j - 1];
        }
        z[j] = d;
      }
    }
  }
  return n;
}

// A warped depth is a splat-weighted mean, and a splat may be an occluder's edge that spills
// over the pixel. Each candidate, nearest first, is moved along the ray onto the surface of the
// camera that sees the nearest one there; it is the pixel's surface when that camera then
// agrees within the tolerance (as the ray casters' first agreement does) and the shading
// confirms it (the cameras that see another surface there discarded, as theirs are). When
// none is, the ray casters' search runs from the nearest candidate on: the warp never shows
// less than they do.
void CpuWarp::resolve_rows(const View& view, const CpuRenderer& shader, const ViewBuffers& out,
                           std::uint32_t first, std::uint32_t stride) noexcept {
  const Intrinsics& k = *view.k;
  const Pose& pose = *view.pose;
  const glm::mat3 to_model = glm::transpose(pose.rotation);
  const glm::vec3 origin = pose.camera_centre();
  const Band& b = view.band;
  const std::uint32_t w = b.width();
  for (std::uint32_t y = b.y0 + first; y < b.y1; y += stride) {
    for (std::uint32_t x = b.x0; x < b.x1; ++x) {
      const std::size_t i = std::size_t{y - b.y0} * w + (x - b.x0);
      const Pixel& px = pixels_[i];
      if (px.cams[0] == kNoCamera) {
        continue;
      }
      glm::vec3 colour(0.0f);
      float z_view = 0.0f;
      float spread = 0.0f;
      if (interior_ && resolve_interior(shader, i, colour, z_view, spread)) {
        // Where the surface slants across the pixel's splats (their depths spread by more than
        // the tolerance) their mean is off the surface by more than the ray casters' depth
        // would be: one step onto the surface of the camera that sees it (settle's first), so
        // that the depth is the surface's as the GLES warp's is. Elsewhere the mean is kept.
        if (spread > tolerance_) {
          const glm::vec3 ray((static_cast<float>(x) + 0.5f - k.cx) / k.fx,
                              (static_cast<float>(y) + 0.5f - k.cy) / k.fy, 1.0f);
          const float length = glm::length(ray);
          const glm::vec3 d = to_model * (ray / length);
          const glm::vec3 p = settle(shader, px, origin + (z_view * length) * d, d, nullptr, 1);
          z_view = (pose.rotation * p + pose.translation).z;
        }
        write(out, k, x, y, colour, z_view);
        continue;
      }
      std::array<float, 6> z{};
      const std::size_t n = candidates(i, z);
      if (n == 0 && !view.search_bare) {
        continue;
      }
      SphericalHit cams;
      for (std::size_t s = 0; s < 3; ++s) {
        cams.vertices[s] = px.cams[s];
        cams.weights[s] = px.weights[s];
      }
      const glm::vec3 ray((static_cast<float>(x) + 0.5f - k.cx) / k.fx,
                          (static_cast<float>(y) + 0.5f - k.cy) / k.fy, 1.0f);
      const float length = glm::length(ray);
      const glm::vec3 d = to_model * (ray / length);
      if (n == 0) {
        // Nothing warped here in a view so near that splats may leave gaps: the search.
        CpuRenderer::Hit found = shader.trace(origin, d, RenderMode::fast, 0.0f);
        if (found.found) {
          found.point = settle(shader, px, found.point, d, nullptr);
          write(out, k, pose, x, y, found);
        }
        continue;
      }
      CpuRenderer::Hit hit{glm::vec3(0.0f), glm::vec3(0.0f), false};
      // The samples at the point found, where they were probed there (settle() reuses them).
      std::optional<std::array<CpuRenderer::Sample, 3>> settled;
      float tried = -kInfinity;
      for (std::size_t j = 0; j < n && !hit.found; ++j) {
        if (z[j] <= tried + discard_) {
          continue;  // the same surface as one already refused
        }
        tried = z[j];
        glm::vec3 point = origin + (z[j] * length) * d;
        std::array<CpuRenderer::Sample, 3> probed{};
        float correction = kInfinity;
        std::size_t nearest = 0;
        for (std::size_t s = 0; s < 3; ++s) {
          if (!(px.weights[s] > 0.0f)) {
            continue;
          }
          probed[s] = shader.probe(px.cams[s], point);
          const CpuRenderer::Sample& p = probed[s];
          if (p.covered && p.depth != kInfinity &&
              std::abs(p.depth - p.distance) < std::abs(correction)) {
            correction = p.depth - p.distance;
            nearest = s;
          }
        }
        if (!(std::abs(correction) <= kLargestCorrection * discard_)) {
          continue;
        }
        if (std::abs(correction) <= tolerance_) {
          hit = shader.shade(cams, point, true, probed.data());  // it agrees where it is
          if (hit.found) {
            settled = probed;
          }
          continue;
        }
        point += correction * d;
        const CpuRenderer::Sample p = shader.probe(px.cams[nearest], point);
        if (!p.covered || !(std::abs(p.depth - p.distance) <= tolerance_)) {
          continue;
        }
        hit = shader.shade(cams, point, true);
      }
      if (!hit.found) {
        hit = shader.trace(origin, d, RenderMode::fast, (z[0] - discard_) * length);
        if (!hit.found) {
          continue;
        }
      }
      hit.point = settle(shader, px, hit.point, d, settled ? settled->data() : nullptr);
      write(out, k, pose, x, y, hit);
    }
  }
}

// A camera's front surface at a pixel is interior where at least kInteriorShare of its splats'
// weight there comes from texels inside their surface; a pixel is interior where each of its
// cameras' is, at depths within the discard distance of each other. A camera that sees
// another surface there, or none, leaves the pixel to the probes: an occluder's edge, and the
// view's own silhouette (where the surface turns away from the view its texels crowd together
// and their splats, as wide as a face-on texel, reach past its edge, which no texel of the
// map marks), are where the cameras disagree. Measured (bench/RESULTS.md): letting such a
// camera be discarded, as the ray casters do, let spilled pixels through (-4 dB at 32x32).
bool CpuWarp::resolve_interior(const CpuRenderer& shader, std::size_t i, glm::vec3& colour,
                               float& z, float& spread) const noexcept {
  const Pixel& px = pixels_[i];
  std::array<float, 3> depth{};
  float lo = kInfinity;
  float hi = -kInfinity;
  for (std::size_t s = 0; s < 3; ++s) {
    if (!(px.weights[s] > 0.0f)) {
      continue;
    }
    const Slot& slot = slots_[i * 3 + s];
    if (!(slot.at_w > 0.0f) || !(slot.at_w >= kInteriorShare * slot.front.w_sum)) {
      return false;
    }
    depth[s] = slot.front.z_sum / slot.front.w_sum;
    lo = std::min(lo, depth[s]);
    hi = std::max(hi, depth[s]);
    spread = std::max(spread, depth[s] - slot.front.z_front);
  }
  if (!(hi - lo <= discard_)) {
    return false;
  }
  colour = glm::vec3(0.0f);
  z = 0.0f;
  for (std::size_t s = 0; s < 3; ++s) {
    const float w = px.weights[s];
    if (!(w > 0.0f)) {
      continue;
    }
    const Slot& slot = slots_[i * 3 + s];
    const auto scale = static_cast<float>(1u << levels_[px.cams[s]]);
    const float inv = 1.0f / slot.front.w_sum;
    const glm::vec2 texel((slot.at_x * inv + 0.5f) * scale, (slot.at_y * inv + 0.5f) * scale);
    colour += w * shader.colour_at(px.cams[s], texel);
    z += w * depth[s];
  }
  // The weights are barycentric (they sum to one).
  return true;
}

void CpuWarp::write(const ViewBuffers& out, const Intrinsics& k, const Pose& pose, std::uint32_t x,
                    std::uint32_t y, const CpuRenderer::Hit& hit) noexcept {
  write(out, k, x, y, hit.colour, (pose.rotation * hit.point + pose.translation).z);
}

void CpuWarp::write(const ViewBuffers& out, const Intrinsics& k, std::uint32_t x, std::uint32_t y,
                    const glm::vec3& colour, float z) noexcept {
  const std::size_t o = std::size_t{y} * k.width + x;
  if (!out.rgb.empty()) {
    out.rgb[o * 3 + 0] = to_u8(colour.r);
    out.rgb[o * 3 + 1] = to_u8(colour.g);
    out.rgb[o * 3 + 2] = to_u8(colour.b);
  }
  if (!out.depth.empty()) {
    out.depth[o] = z;
  }
  if (!out.mask.empty()) {
    out.mask[o] = 255;
  }
}

// The depth a surface found is given: where the ray meets the surface of the pixel's most
// weighted camera that sees it (within the discard distance), two steps along the ray onto
// that camera's surface. The depth then depends on the surface found, not on the warped depth
// it was found from, nor on which of the tolerance's samples confirmed it (the GLES warp,
// whose warped depths differ, settles the same way).
glm::vec3 CpuWarp::settle(const CpuRenderer& shader, const Pixel& px, glm::vec3 x,
                          const glm::vec3& d, const CpuRenderer::Sample* probed,
                          int steps) const noexcept {
  // The cameras by weight, heaviest first, ties in slot order (an insertion sort: no
  // allocation, unlike std::stable_sort's buffer).
  std::array<std::size_t, 3> order{0, 1, 2};
  for (std::size_t i = 1; i < 3; ++i) {
    for (std::size_t j = i; j > 0 && px.weights[order[j]] > px.weights[order[j - 1]]; --j) {
      std::swap(order[j], order[j - 1]);
    }
  }
  const auto correction = [&](std::uint16_t cam, const glm::vec3& at) {
    const CpuRenderer::Projection p = shader.project(cam, at);
    const float depth = p.covered ? shader.depth_at(cam, p.texel) : kInfinity;
    return depth == kInfinity ? kInfinity : depth - p.distance;
  };
  for (const std::size_t s : order) {
    if (!(px.weights[s] > 0.0f)) {
      continue;
    }
    const float first = probed == nullptr ? correction(px.cams[s], x)
                        : probed[s].covered && probed[s].depth != kInfinity
                            ? probed[s].depth - probed[s].distance
                            : kInfinity;
    if (!(std::abs(first) <= discard_)) {
      continue;  // this camera sees another surface here
    }
    x += first * d;
    if (steps < 2) {
      return x;
    }
    const float second = correction(px.cams[s], x);
    if (std::abs(second) <= discard_) {
      x += second * d;
    }
    return x;
  }
  return x;
}

void CpuWarp::render(const CpuRenderer& shader, const Intrinsics& k, const Pose& pose,
                     const ViewBuffers& out, WorkerPool* pool) noexcept {
  std::fill(out.rgb.begin(), out.rgb.end(), std::uint8_t{0});
  std::fill(out.depth.begin(), out.depth.end(), 0.0f);
  std::fill(out.mask.begin(), out.mask.end(), std::uint8_t{0});
  Band rect{};
  if (!object_rect(k, pose, rect)) {
    return;
  }
  const std::uint32_t lanes = pool != nullptr ? static_cast<std::uint32_t>(pool->lanes()) : 1;
  // The widest a finest texel can look: the map's centre (where its texels span the most),
  // seen from its camera's farthest object point, at the object's nearest view depth.
  const LightFieldInfo& info = lf_->info();
  const WarpLevels& levels = lf_->warp_levels();
  const std::uint32_t r0 = levels.resolution(0);
  const float angle = levels.texels(0)[std::size_t{r0 / 2} * r0 + r0 / 2].angle;
  const float z_near = (pose.rotation * info.centre + pose.translation).z - info.object_radius;
  const bool search_bare = z_near <= kNearest || angle * (info.camera_radius + info.object_radius) *
                                                         std::max(k.fx, k.fy) / z_near >
                                                     kLargestSplat;
  const auto band_rows =
      static_cast<std::uint32_t>(std::max<std::size_t>(kBandPixels / rect.width(), 1));
  for (std::uint32_t y0 = rect.y0; y0 < rect.y1; y0 += band_rows) {
    const View view{
        &k, &pose, {rect.x0, y0, rect.x1, std::min(y0 + band_rows, rect.y1)}, search_bare};
    auto locate = [&](std::size_t first, std::size_t) noexcept {
      locate_rows(view, static_cast<std::uint32_t>(first), lanes);
    };
    if (pool != nullptr) {
      pool->run(lanes, locate);
    } else {
      locate_rows(view, 0, 1);
    }
    // The cameras the band's pixels use, and where.
    involved_.clear();
    const std::uint32_t bw = view.band.width();
    const std::uint32_t bh = view.band.y1 - view.band.y0;
    for (std::uint32_t y = 0; y < bh; ++y) {
      for (std::uint32_t x = 0; x < bw; ++x) {
        const Pixel& px = pixels_[std::size_t{y} * bw + x];
        if (px.cams[0] == kNoCamera) {
          continue;
        }
        for (std::size_t s = 0; s < 3; ++s) {
          if (!(px.weights[s] > 0.0f)) {
            continue;
          }
          const std::uint16_t cam = px.cams[s];
          Rect& r = rects_[cam];
          const auto ux = static_cast<std::uint16_t>(x);
          const auto uy = static_cast<std::uint16_t>(y);
          if (used_[cam] == 0) {
            used_[cam] = 1;
            involved_.push_back(cam);
            r = {ux, uy, ux, uy};
          } else {
            r = {std::min(r.x0, ux), std::min(r.y0, uy), std::max(r.x1, ux), std::max(r.y1, uy)};
          }
        }
      }
    }
    // A cache's worth of cameras at a time: their maps at their levels made (those not held
    // from an earlier view), then warped. (A round's first request always finds a slot.)
    for (std::size_t c0 = 0; c0 < involved_.size();) {
      cache_.begin();
      std::size_t n = 0;
      while (c0 + n < involved_.size()) {
        const std::uint16_t cam = involved_[c0 + n];
        const std::uint32_t level = level_for(k, pose, cam);
        keys_[n] = {cam, static_cast<std::uint16_t>(level), texel_bounds(view, cam, level)};
        levels_[cam] = static_cast<std::uint8_t>(level);
        if (!cache_.request(keys_[n])) {
          break;  // the cache is full: these first, the rest in the next round
        }
        ++n;
      }
      auto fill = [&](std::size_t i, std::size_t lane) noexcept { cache_.fill(i, lane); };
      auto warp = [&](std::size_t c, std::size_t lane) noexcept {
        warp_camera(view, keys_[c], cache_.map(c), memory_[lane]);
      };
      if (pool != nullptr) {
        pool->run(cache_.fills(), fill);
        pool->run(n, warp);
      } else {
        for (std::size_t i = 0; i < cache_.fills(); ++i) {
          fill(i, 0);
        }
        for (std::size_t c = 0; c < n; ++c) {
          warp(c, 0);
        }
      }
      c0 += n;
    }
    for (const std::uint16_t cam : involved_) {
      used_[cam] = 0;
    }
    auto resolve = [&](std::size_t first, std::size_t) noexcept {
      resolve_rows(view, shader, out, static_cast<std::uint32_t>(first), lanes);
    };
    if (pool != nullptr) {
      pool->run(lanes, resolve);
    } else {
      resolve_rows(view, shader, out, 0, 1);
    }
  }
}

}  // namespace lfr::lf::detail
