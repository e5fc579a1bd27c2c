#pragma once
// A bounding-volume hierarchy over a mesh's triangles, for casting rays: the parabolic
// maps of light-field acquisition are filled one ray per texel (the parabolic projection
// bends straight edges, so rays are exact where a rasteriser would have to subdivide).
// Built once (offline); intersect() is iterative with a fixed stack and allocates nothing.

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/lf/offline/mesh.hpp"

namespace lfr::lf {

struct RayHit {
  float t = 0.0f;  // distance along the (unit) direction
  std::uint32_t triangle = 0;
  float b1 = 0.0f;  // barycentric weights of corners 1 and 2
  float b2 = 0.0f;
};

class MeshBvh {
 public:
  explicit MeshBvh(const Mesh& mesh);

  // Nearest hit with t in (0, t_max); `direction` must be unit length.
  [[nodiscard]] std::optional<RayHit> intersect(const glm::vec3& origin, const glm::vec3& direction,
                                                float t_max) const noexcept;

  [[nodiscard]] std::size_t node_count() const noexcept { return nodes_.size(); }
  [[nodiscard]] int depth() const noexcept { return depth_; }

 private:
  struct Node {
    glm::vec3 lo;
    std::uint32_t first;  // leaf: first index into order_; inner: left child (right = +1)
    glm::vec3 hi;
    std::uint32_t count;  // leaf: number of triangles; inner: 0
  };
  struct Tri {
    glm::vec3 v0;
    glm::vec3 e1;
    glm::vec3 e2;
  };

  std::vector<Node> nodes_;
  std::vector<Tri> tris_;             // in leaf order
  std::vector<std::uint32_t> order_;  // leaf order -> mesh triangle index
  int depth_ = 0;
};

}  // namespace lfr::lf
