#include "pose/surface_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace lfr::recog::detail {
namespace {

constexpr std::uint32_t kGridSide = 64;   // nearest-point cells per side
constexpr std::uint32_t kMergeSide = 96;  // points merged per cell of this finer grid
constexpr float kHalfExtent = 1.25f;      // the cube's half side, in radii
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
// Neighbouring pixels further apart in depth than this share of the radius lie on
// different surfaces (a silhouette or a fold): no normal from them.
constexpr float kMaxDepthStep = 0.15f;
// Seen more obliquely than this (the cosine between the normal and the ray), a pixel's
// depth and normal are unreliable.
constexpr float kMinFacing = 0.25f;

std::uint32_t face_of(const glm::vec3& n) noexcept {
  const glm::vec3 a = glm::abs(n);
  const std::uint32_t axis = a.x >= a.y && a.x >= a.z ? 0U : (a.y >= a.z ? 1U : 2U);
  return 2 * axis + (n[static_cast<glm::length_t>(axis)] < 0.0f ? 1U : 0U);
}

}  // namespace

SurfaceModel::SurfaceModel(const glm::vec3& centre, float radius)
    : origin_(centre - glm::vec3(kHalfExtent * radius)),
      radius_(radius),
      cell_(2.0f * kHalfExtent * radius / static_cast<float>(kGridSide)) {}

void SurfaceModel::add_view(const lf::ViewImage& image, const lf::Intrinsics& k,
                            const lf::Pose& pose) {
  const auto point = [&](std::uint32_t x, std::uint32_t y) noexcept {
    const float z = image.depth[std::size_t{y} * k.width + x];
    return glm::vec3((static_cast<float>(x) + 0.5f - k.cx) / k.fx * z,
                     (static_cast<float>(y) + 0.5f - k.cy) / k.fy * z, z);
  };
  const glm::mat3 to_object = glm::transpose(pose.rotation);
  const float max_step = kMaxDepthStep * radius_;
  for (std::uint32_t y = 1; y + 1 < k.height; ++y) {
    for (std::uint32_t x = 1; x + 1 < k.width; ++x) {
      const std::size_t p = std::size_t{y} * k.width + x;
      const float z = image.depth[p];
      const std::array<float, 4> around{image.depth[p - 1], image.depth[p + 1],
                                        image.depth[p - k.width], image.depth[p + k.width]};
      if (image.mask[p] == 0 || !(z > 0.0f) ||
          std::any_of(around.begin(), around.end(),
                      [&](float d) { return !(d > 0.0f) || std::fabs(d - z) > max_step; })) {
        continue;
      }
      const glm::vec3 c = point(x, y);
      glm::vec3 n =
          glm::cross(point(x + 1, y) - point(x - 1, y), point(x, y + 1) - point(x, y - 1));
      const float len = glm::length(n);
      if (!(len > 0.0f)) {
        continue;
      }
      n /= len;
      const float facing = -glm::dot(n, glm::normalize(c));
      if (std::fabs(facing) < kMinFacing) {
        continue;
      }
      n = facing < 0.0f ? -n : n;  // towards the camera
      points_.push_back({to_object * (c - pose.translation), to_object * n});
    }
  }
}

glm::vec3 SurfaceModel::cell_centre(std::uint32_t cx, std::uint32_t cy,
                                    std::uint32_t cz) const noexcept {
  return origin_ + cell_ * (glm::vec3(static_cast<float>(cx), static_cast<float>(cy),
                                      static_cast<float>(cz)) +
                            0.5f);
}

void SurfaceModel::finish() {
  // Merge: the mean position and normal of the points that share a fine cell and a face.
  const float merge_cell = 2.0f * kHalfExtent * radius_ / static_cast<float>(kMergeSide);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys;
  keys.reserve(points_.size());
  for (std::uint32_t i = 0; i < points_.size(); ++i) {
    const glm::vec3 g = (points_[i].position - origin_) / merge_cell;
    if (!(g.x >= 0.0f && g.y >= 0.0f && g.z >= 0.0f && g.x < kMergeSide && g.y < kMergeSide &&
          g.z < kMergeSide)) {
      continue;
    }
    const auto cell =
        (static_cast<std::uint64_t>(g.z) * kMergeSide + static_cast<std::uint64_t>(g.y)) *
            kMergeSide +
        static_cast<std::uint64_t>(g.x);
    keys.emplace_back(cell * 6 + face_of(points_[i].normal), i);
  }
  std::sort(keys.begin(), keys.end());
  std::vector<SurfacePoint> merged;
  for (std::size_t a = 0; a < keys.size();) {
    std::size_t b = a;
    SurfacePoint sum;
    while (b < keys.size() && keys[b].first == keys[a].first) {
      sum.position += points_[keys[b].second].position;
      sum.normal += points_[keys[b].second].normal;
      ++b;
    }
    const float len = glm::length(sum.normal);
    if (len > 0.0f) {
      merged.push_back({sum.position / static_cast<float>(b - a), sum.normal / len});
    }
    a = b;
  }
  points_ = std::move(merged);
  points_.shrink_to_fit();
  if (points_.empty()) {
    return;
  }
  // Seeds: each cell's nearest point among those inside it.
  grid_.assign(std::size_t{kGridSide} * kGridSide * kGridSide, kNone);
  std::vector<float> distance(grid_.size(), INFINITY);
  for (std::uint32_t i = 0; i < points_.size(); ++i) {
    const glm::vec3 g = (points_[i].position - origin_) / cell_;
    const auto cx = std::min(static_cast<std::uint32_t>(g.x), kGridSide - 1);
    const auto cy = std::min(static_cast<std::uint32_t>(g.y), kGridSide - 1);
    const auto cz = std::min(static_cast<std::uint32_t>(g.z), kGridSide - 1);
    const std::size_t c = (std::size_t{cz} * kGridSide + cy) * kGridSide + cx;
    const float d = glm::length(points_[i].position - cell_centre(cx, cy, cz));
    if (d < distance[c]) {
      distance[c] = d;
      grid_[c] = i;
    }
  }
  // Propagation: a cell adopts a neighbour's point when it is nearer than its own.
  const auto sweep = [&](bool forward) {
    const auto side = static_cast<std::int32_t>(kGridSide);
    const std::int32_t dir = forward ? 1 : -1;
    for (std::int32_t i = 0; i < side; ++i) {
      const std::int32_t z = forward ? i : side - 1 - i;
      for (std::int32_t j = 0; j < side; ++j) {
        const std::int32_t y = forward ? j : side - 1 - j;
        for (std::int32_t l = 0; l < side; ++l) {
          const std::int32_t x = forward ? l : side - 1 - l;
          const std::size_t c =
              (static_cast<std::size_t>(z) * kGridSide + static_cast<std::size_t>(y)) * kGridSide +
              static_cast<std::size_t>(x);
          const glm::vec3 centre =
              cell_centre(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y),
                          static_cast<std::uint32_t>(z));
          // The 13 neighbours this sweep has already visited.
          for (std::int32_t dz = -1; dz <= 0; ++dz) {
            for (std::int32_t dy = -1; dy <= 1; ++dy) {
              for (std::int32_t dx = -1; dx <= 1; ++dx) {
                if ((dz == 0 && dy > 0) || (dz == 0 && dy == 0 && dx >= 0)) {
                  continue;
                }
                const std::int32_t nx = x + dir * dx;
                const std::int32_t ny = y + dir * dy;
                const std::int32_t nz = z + dir * dz;
                if (nx < 0 || ny < 0 || nz < 0 || nx >= side || ny >= side || nz >= side) {
                  continue;
                }
                const std::uint32_t q = grid_[(static_cast<std::size_t>(nz) * kGridSide +
                                               static_cast<std::size_t>(ny)) *
                                                  kGridSide +
                                              static_cast<std::size_t>(nx)];
                if (q == kNone || q == grid_[c]) {
                  continue;
                }
                const float d = glm::length(points_[q].position - centre);
                if (d < distance[c]) {
                  distance[c] = d;
                  grid_[c] = q;
                }
              }
            }
          }
        }
      }
    }
  };
  for (int round = 0; round < 2; ++round) {
    sweep(true);
    sweep(false);
  }
}

const SurfacePoint* SurfaceModel::nearest(const glm::vec3& x) const noexcept {
  if (grid_.empty()) {
    return nullptr;
  }
  const glm::vec3 g = (x - origin_) / cell_;
  if (!(g.x >= 0.0f && g.y >= 0.0f && g.z >= 0.0f && g.x < kGridSide && g.y < kGridSide &&
        g.z < kGridSide)) {
    return nullptr;
  }
  const std::uint32_t i =
      grid_[(static_cast<std::size_t>(g.z) * kGridSide + static_cast<std::size_t>(g.y)) *
                kGridSide +
            static_cast<std::size_t>(g.x)];
  return i == kNone ? nullptr : &points_[i];
}

}  // namespace lfr::recog::detail
