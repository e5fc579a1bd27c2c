// Direction -> spherical triangle: the cube-map candidate table and the exact tests.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "lfr/lf/geometry/icosphere.hpp"

namespace lfr::lf {
namespace {

// How far outside (as a barycentric weight) a direction may be and still count as inside:
// float rounding on shared edges, never a real miss.
constexpr float kInsideTolerance = -1e-5f;

// Smallest barycentric weight, a signed "how deep inside" measure comparable across triangles.
float depth_inside(const SphericalHit& h) {
  return std::min({h.weights[0], h.weights[1], h.weights[2]});
}

}  // namespace

SphericalHit Icosphere::hit(std::uint32_t t, const glm::vec3& d) const noexcept {
  const EdgeNormals& e = normals_.back()[t];
  SphericalHit h;
  h.triangle = t;
  h.vertices = levels_.back()[t].v;
  const float w0 = glm::dot(d, e.n[0]);
  const float w1 = glm::dot(d, e.n[1]);
  const float w2 = glm::dot(d, e.n[2]);
  const float sum = w0 + w1 + w2;
  // sum > 0 for any direction within 90 degrees of the triangle; others are far outside.
  const float inv = sum > 0.0f ? 1.0f / sum : 0.0f;
  h.weights = {w0 * inv, w1 * inv, w2 * inv};
  if (sum <= 0.0f) {
    h.weights = {-1.0f, -1.0f, -1.0f};
  }
  return h;
}

SphericalHit Icosphere::locate_hierarchical(const glm::vec3& d) const noexcept {
  // Level 0: the best of the 20 faces; then the best of the 4 children, level by level.
  auto weight_depth = [&](std::size_t level, std::uint32_t t) {
    const EdgeNormals& e = normals_[level][t];
    const float w0 = glm::dot(d, e.n[0]);
    const float w1 = glm::dot(d, e.n[1]);
    const float w2 = glm::dot(d, e.n[2]);
    const float sum = w0 + w1 + w2;
    return sum > 0.0f ? std::min({w0, w1, w2}) / sum : -1.0f;
  };
  std::uint32_t best = 0;
  float best_depth = -2.0f;
  for (std::uint32_t t = 0; t < 20; ++t) {
    const float depth = weight_depth(0, t);
    if (depth > best_depth) {
      best_depth = depth;
      best = t;
    }
  }
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    const std::uint32_t first = best * 4;
    best_depth = -2.0f;
    for (std::uint32_t t = first; t < first + 4; ++t) {
      const float depth = weight_depth(l, t);
      if (depth > best_depth) {
        best_depth = depth;
        best = t;
      }
    }
  }
  return hit(best, d);
}

std::uint32_t Icosphere::table_cell(const glm::vec3& d) const noexcept {
  const glm::vec3 a = glm::abs(d);
  std::uint32_t face = 0;
  float s = 0.0f;
  float t = 0.0f;
  float major = 0.0f;
  if (a.x >= a.y && a.x >= a.z) {
    face = d.x >= 0.0f ? 0u : 1u;
    major = a.x;
    s = d.y;
    t = d.z;
  } else if (a.y >= a.z) {
    face = d.y >= 0.0f ? 2u : 3u;
    major = a.y;
    s = d.z;
    t = d.x;
  } else {
    face = d.z >= 0.0f ? 4u : 5u;
    major = a.z;
    s = d.x;
    t = d.y;
  }
  const float n = static_cast<float>(table_n_);
  const float inv = major > 0.0f ? 0.5f / major : 0.0f;
  const auto clamp_cell = [&](float x) {
    const float c = (x * inv + 0.5f) * n;
    return static_cast<std::uint32_t>(std::clamp(c, 0.0f, n - 1.0f));
  };
  return (face * table_n_ + clamp_cell(s)) * table_n_ + clamp_cell(t);
}

void Icosphere::build_table() {
  // Cells a little smaller than the triangles, so that each cell meets only a few of them.
  table_n_ = 2u << static_cast<unsigned>(level_);
  const std::uint32_t cells = 6 * table_n_ * table_n_;
  std::vector<std::vector<std::uint32_t>> candidates(cells);
  // Sample each cell on a grid that includes its corners and edges; every triangle seen is
  // a candidate. A sliver missed by the samples is caught by the fallback in locate().
  constexpr int kSamples = 2;
  const float n = static_cast<float>(table_n_);
  for (std::uint32_t face = 0; face < 6; ++face) {
    for (std::uint32_t i = 0; i < table_n_; ++i) {
      for (std::uint32_t j = 0; j < table_n_; ++j) {
        auto& list = candidates[(face * table_n_ + i) * table_n_ + j];
        for (int si = 0; si <= kSamples; ++si) {
          for (int sj = 0; sj <= kSamples; ++sj) {
            const float s =
                ((static_cast<float>(i) + static_cast<float>(si) / kSamples) / n) * 2.0f - 1.0f;
            const float t =
                ((static_cast<float>(j) + static_cast<float>(sj) / kSamples) / n) * 2.0f - 1.0f;
            const float sign = (face % 2 == 0) ? 1.0f : -1.0f;
            glm::vec3 d;
            switch (face / 2) {
              case 0:
                d = {sign, s, t};
                break;
              case 1:
                d = {t, sign, s};
                break;
              default:
                d = {s, t, sign};
                break;
            }
            const std::uint32_t tri = locate_hierarchical(glm::normalize(d)).triangle;
            if (std::find(list.begin(), list.end(), tri) == list.end()) {
              list.push_back(tri);
            }
          }
        }
      }
    }
  }
  // Triangles across an edge from a sampled one catch slivers that fall between samples.
  for (auto& list : candidates) {
    const std::size_t sampled = list.size();
    for (std::size_t k = 0; k < sampled; ++k) {
      for (const std::uint32_t u : triangle_neighbours_[list[k]]) {
        if (std::find(list.begin(), list.end(), u) == list.end()) {
          list.push_back(u);
        }
      }
    }
  }
  table_offsets_.assign(1, 0);
  table_max_ = 0;
  for (const auto& list : candidates) {
    table_triangles_.insert(table_triangles_.end(), list.begin(), list.end());
    table_offsets_.push_back(static_cast<std::uint32_t>(table_triangles_.size()));
    table_max_ = std::max(table_max_, static_cast<std::uint32_t>(list.size()));
  }
}

SphericalHit Icosphere::locate(const glm::vec3& direction, bool* used_fallback) const noexcept {
  const std::uint32_t cell = table_cell(direction);
  SphericalHit best;
  float best_depth = -2.0f;
  for (std::uint32_t k = table_offsets_[cell]; k < table_offsets_[cell + 1]; ++k) {
    const SphericalHit h = hit(table_triangles_[k], direction);
    const float depth = depth_inside(h);
    if (depth >= 0.0f) {
      if (used_fallback != nullptr) {
        *used_fallback = false;
      }
      return h;
    }
    if (depth > best_depth) {
      best_depth = depth;
      best = h;
    }
  }
  if (best_depth >= kInsideTolerance) {
    if (used_fallback != nullptr) {
      *used_fallback = false;
    }
    return best;
  }
  if (used_fallback != nullptr) {
    *used_fallback = true;
  }
  return locate_hierarchical(direction);
}

SphericalHit Icosphere::locate_brute_force(const glm::vec3& direction) const noexcept {
  SphericalHit best;
  float best_depth = -2.0f;
  for (std::uint32_t t = 0; t < levels_.back().size(); ++t) {
    const SphericalHit h = hit(t, direction);
    const float depth = depth_inside(h);
    if (depth > best_depth) {
      best_depth = depth;
      best = h;
    }
  }
  return best;
}

}  // namespace lfr::lf
