#include "pose/contour_alignment.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "lfr/recog/pose/pnp.hpp"

namespace lfr::recog::detail {
namespace {

// A surface point is on the outline where its normal is this close to perpendicular to the
// ray (|cos| below it).
constexpr float kEdgeOn = 0.25f;
constexpr std::size_t kMinPairs = 12;
// The reach, pixels: from this share of the window's size down to kEndReach.
constexpr float kStartReachShare = 0.15f;
constexpr float kEndReach = 2.0f;
constexpr std::uint32_t kStepsPerRound = 3;

}  // namespace

ContourField::ContourField(std::size_t max_pixels) : nearest_(max_pixels, -1) {}

bool ContourField::build(std::span<const std::uint8_t> mask, std::uint32_t frame_width,
                         std::uint32_t frame_height, const Roi& window) noexcept {
  const std::int32_t x0 = std::max(window.x, 0);
  const std::int32_t y0 = std::max(window.y, 0);
  const std::int32_t x1 = std::min(window.x + window.width, static_cast<std::int32_t>(frame_width));
  const std::int32_t y1 =
      std::min(window.y + window.height, static_cast<std::int32_t>(frame_height));
  window_ = {x0, y0, x1 - x0, y1 - y0};
  const std::int32_t w = window_.width;
  const std::int32_t h = window_.height;
  if (w <= 2 || h <= 2 ||
      static_cast<std::size_t>(w) * static_cast<std::size_t>(h) > nearest_.size()) {
    window_ = {};
    return false;
  }
  // Window index of (x, y), in size_t before any product.
  const auto cell = [w](std::int32_t x, std::int32_t y) noexcept {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
  };
  const auto at = [&](std::int32_t x, std::int32_t y) noexcept {
    return mask[static_cast<std::size_t>(y0 + y) * frame_width +
                static_cast<std::size_t>(x0 + x)] != 0;
  };
  bool any = false;
  for (std::int32_t y = 0; y < h; ++y) {
    for (std::int32_t x = 0; x < w; ++x) {
      const bool edge = at(x, y) && ((x > 0 && !at(x - 1, y)) || (x + 1 < w && !at(x + 1, y)) ||
                                     (y > 0 && !at(x, y - 1)) || (y + 1 < h && !at(x, y + 1)));
      nearest_[cell(x, y)] = edge ? y * w + x : -1;
      any = any || edge;
    }
  }
  if (!any) {
    window_ = {};
    return false;
  }
  const auto d2 = [&](std::int32_t x, std::int32_t y, std::int32_t n) noexcept {
    const std::int32_t dx = x - n % w;
    const std::int32_t dy = y - n / w;
    return dx * dx + dy * dy;
  };
  for (int pass = 0; pass < 2; ++pass) {
    const bool forward = pass == 0;
    for (std::int32_t j = 0; j < h; ++j) {
      const std::int32_t y = forward ? j : h - 1 - j;
      for (std::int32_t i = 0; i < w; ++i) {
        const std::int32_t x = forward ? i : w - 1 - i;
        std::int32_t& best = nearest_[cell(x, y)];
        const std::int32_t s = forward ? -1 : 1;
        const std::int32_t around[4][2] = {{s, 0}, {-1, s}, {0, s}, {1, s}};
        for (const auto& o : around) {
          const std::int32_t nx = x + o[0];
          const std::int32_t ny = y + o[1];
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) {
            continue;
          }
          const std::int32_t n = nearest_[cell(nx, ny)];
          if (n >= 0 && (best < 0 || d2(x, y, n) < d2(x, y, best))) {
            best = n;
          }
        }
      }
    }
  }
  return true;
}

bool ContourField::nearest(float u, float v, glm::vec2& out) const noexcept {
  const auto x = static_cast<std::int32_t>(std::floor(u)) - window_.x;
  const auto y = static_cast<std::int32_t>(std::floor(v)) - window_.y;
  if (!(u == u) || !(v == v) || x < 0 || y < 0 || x >= window_.width || y >= window_.height) {
    return false;
  }
  const std::int32_t n =
      nearest_[static_cast<std::size_t>(y) * static_cast<std::size_t>(window_.width) +
               static_cast<std::size_t>(x)];
  if (n < 0) {
    return false;
  }
  const std::int32_t row = n / window_.width;  // the window's row and column of it
  const std::int32_t column = n % window_.width;
  out = {static_cast<float>(window_.x + column) + 0.5f, static_cast<float>(window_.y + row) + 0.5f};
  return true;
}

lf::Pose align_to_contour(const SurfaceModel& model, const ContourField& field,
                          const lf::Intrinsics& k, const lf::Pose& start, float window_size,
                          ContourScratch& scratch, std::uint32_t iterations) noexcept {
  const auto points = model.points();
  if (points.empty() || scratch.object.empty()) {
    return start;
  }
  lf::Pose pose = start;
  const std::size_t capacity = scratch.object.size();
  for (std::uint32_t it = 0; it < iterations; ++it) {
    const float f =
        iterations > 1 ? static_cast<float>(it) / static_cast<float>(iterations - 1) : 1.0f;
    const float start_reach = std::max(kEndReach, kStartReachShare * window_size);
    const float reach = start_reach * std::pow(kEndReach / start_reach, f);
    // The outline points, every stride-th (an even sample around the outline).
    std::size_t outline = 0;
    for (const SurfacePoint& p : points) {
      const glm::vec3 m = pose.rotation * p.position + pose.translation;
      outline +=
          m.z > 0.0f && std::fabs(glm::dot(pose.rotation * p.normal, m)) < kEdgeOn * glm::length(m)
              ? 1U
              : 0U;
    }
    const std::size_t stride = std::max<std::size_t>(1, (outline + capacity - 1) / capacity);
    std::size_t n = 0;
    std::size_t seen = 0;
    for (const SurfacePoint& p : points) {
      const glm::vec3 m = pose.rotation * p.position + pose.translation;
      if (!(m.z > 0.0f) ||
          !(std::fabs(glm::dot(pose.rotation * p.normal, m)) < kEdgeOn * glm::length(m))) {
        continue;
      }
      if (seen++ % stride != 0 || n == capacity) {
        continue;
      }
      const float u = k.fx * m.x / m.z + k.cx;
      const float v = k.fy * m.y / m.z + k.cy;
      glm::vec2 edge;
      if (!field.nearest(u, v, edge) || glm::distance(edge, glm::vec2(u, v)) > reach) {
        continue;
      }
      scratch.object[n] = p.position;
      scratch.image[n] = edge;
      ++n;
    }
    if (n < kMinPairs) {
      break;
    }
    pose = refine_pose(pose, std::span(scratch.object).first(n), std::span(scratch.image).first(n),
                       k, kStepsPerRound);
  }
  return pose;
}

}  // namespace lfr::recog::detail
