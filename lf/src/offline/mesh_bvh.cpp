#include "lfr/lf/offline/mesh_bvh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace lfr::lf {
namespace {

constexpr std::uint32_t kLeafSize = 4;
constexpr int kMaxDepth = 60;  // the traversal stack holds one entry per level

}  // namespace

MeshBvh::MeshBvh(const Mesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  std::vector<glm::vec3> centroid(n);
  std::vector<glm::vec3> lo(n);
  std::vector<glm::vec3> hi(n);
  order_.resize(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const auto& tri = mesh.triangles[t];
    const glm::vec3 a = mesh.positions[tri[0]];
    const glm::vec3 b = mesh.positions[tri[1]];
    const glm::vec3 c = mesh.positions[tri[2]];
    lo[t] = glm::min(a, glm::min(b, c));
    hi[t] = glm::max(a, glm::max(b, c));
    centroid[t] = (a + b + c) / 3.0f;
    order_[t] = t;
  }
  // Iterative build (explicit work list): median split on the longest centroid axis.
  struct Work {
    std::uint32_t node;
    std::uint32_t first;
    std::uint32_t count;
    int depth;
  };
  std::vector<Work> work;
  nodes_.push_back({});
  work.push_back({0, 0, static_cast<std::uint32_t>(n), 1});
  while (!work.empty()) {
    const Work w = work.back();
    work.pop_back();
    depth_ = std::max(depth_, w.depth);
    glm::vec3 box_lo(std::numeric_limits<float>::max());
    glm::vec3 box_hi(std::numeric_limits<float>::lowest());
    glm::vec3 c_lo = box_lo;
    glm::vec3 c_hi = box_hi;
    for (std::uint32_t i = w.first; i < w.first + w.count; ++i) {
      const std::uint32_t t = order_[i];
      box_lo = glm::min(box_lo, lo[t]);
      box_hi = glm::max(box_hi, hi[t]);
      c_lo = glm::min(c_lo, centroid[t]);
      c_hi = glm::max(c_hi, centroid[t]);
    }
    Node& node = nodes_[w.node];
    node.lo = box_lo;
    node.hi = box_hi;
    const glm::vec3 extent = c_hi - c_lo;
    const float longest = std::max({extent.x, extent.y, extent.z});
    if (w.count <= kLeafSize || w.depth >= kMaxDepth || longest <= 0.0f) {
      node.first = w.first;
      node.count = w.count;
      continue;
    }
    const int axis = extent.x == longest ? 0 : (extent.y == longest ? 1 : 2);
    const std::uint32_t half = w.count / 2;
    auto* begin = order_.data() + w.first;
    std::nth_element(begin, begin + half, begin + w.count, [&](std::uint32_t a, std::uint32_t b) {
      return centroid[a][axis] < centroid[b][axis];
    });
    const auto left = static_cast<std::uint32_t>(nodes_.size());
    nodes_[w.node].first = left;
    nodes_[w.node].count = 0;
    nodes_.push_back({});
    nodes_.push_back({});
    work.push_back({left, w.first, half, w.depth + 1});
    work.push_back({left + 1, w.first + half, w.count - half, w.depth + 1});
  }
  tris_.reserve(n);
  for (const std::uint32_t t : order_) {
    const auto& tri = mesh.triangles[t];
    const glm::vec3 a = mesh.positions[tri[0]];
    tris_.push_back({a, mesh.positions[tri[1]] - a, mesh.positions[tri[2]] - a});
  }
}

std::optional<RayHit> MeshBvh::intersect(const glm::vec3& origin, const glm::vec3& direction,
                                         float t_max) const noexcept {
  if (nodes_.empty() || tris_.empty()) {
    return std::nullopt;
  }
  // Axis-parallel rays: a zero component would give 0 * inf = NaN in the slab test for a box
  // face through the origin, so zeros become tiny numbers (finite, huge inverses).
  glm::vec3 safe = direction;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(safe[i]) < 1e-20f) {
      safe[i] = 1e-20f;
    }
  }
  const glm::vec3 inv = 1.0f / safe;
  auto box_entry = [&](const Node& node, float limit) {
    const glm::vec3 t0 = (node.lo - origin) * inv;
    const glm::vec3 t1 = (node.hi - origin) * inv;
    const glm::vec3 tn = glm::min(t0, t1);
    const glm::vec3 tf = glm::max(t0, t1);
    const float enter = std::max({tn.x, tn.y, tn.z, 0.0f});
    const float exit = std::min({tf.x, tf.y, tf.z, limit});
    return enter <= exit ? enter : std::numeric_limits<float>::infinity();
  };
  std::optional<RayHit> best;
  float limit = t_max;
  std::array<std::uint32_t, kMaxDepth * 2 + 2> stack{};
  std::size_t top = 0;
  if (box_entry(nodes_[0], limit) == std::numeric_limits<float>::infinity()) {
    return std::nullopt;
  }
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        // Moeller-Trumbore.
        const Tri& tri = tris_[i];
        const glm::vec3 p = glm::cross(direction, tri.e2);
        const float det = glm::dot(tri.e1, p);
        if (std::abs(det) < 1e-12f) {
          continue;
        }
        const float inv_det = 1.0f / det;
        const glm::vec3 s = origin - tri.v0;
        const float b1 = glm::dot(s, p) * inv_det;
        if (b1 < 0.0f || b1 > 1.0f) {
          continue;
        }
        const glm::vec3 q = glm::cross(s, tri.e1);
        const float b2 = glm::dot(direction, q) * inv_det;
        if (b2 < 0.0f || b1 + b2 > 1.0f) {
          continue;
        }
        const float t = glm::dot(tri.e2, q) * inv_det;
        if (t > 0.0f && t < limit) {
          limit = t;
          best = RayHit{t, order_[i], b1, b2};
        }
      }
      continue;
    }
    const float near_left = box_entry(nodes_[node.first], limit);
    const float near_right = box_entry(nodes_[node.first + 1], limit);
    // Push the farther child first so the nearer one is visited next.
    const bool left_first = near_left <= near_right;
    const std::uint32_t first = left_first ? node.first : node.first + 1;
    const std::uint32_t second = left_first ? node.first + 1 : node.first;
    const float near_first = left_first ? near_left : near_right;
    const float near_second = left_first ? near_right : near_left;
    if (near_second != std::numeric_limits<float>::infinity()) {
      stack[top++] = second;
    }
    if (near_first != std::numeric_limits<float>::infinity()) {
      stack[top++] = first;
    }
  }
  return best;
}

}  // namespace lfr::lf
