#pragma once
// The spherical parameterisation of a light field (paper, section 2.1): an icosahedron
// refined by 1-to-4 subdivision with every new vertex pushed onto the unit sphere. Level L
// has 10 * 4^L + 2 vertices (12, 42, 162, 642, 2562, 10242) and 20 * 4^L triangles; each
// vertex is a camera looking at the centre.
//
// locate() finds, in constant time, the spherical triangle a direction passes through and
// the direction's barycentric weights in it: a cube-map table gives each direction a few
// candidate triangles, an exact test picks the right one, and the subdivision hierarchy is
// the (rarely taken) fallback when the table has no candidate containing the direction.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "lfr/lf/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::lf {

inline constexpr int kMaxIcosphereLevel = 5;

// Vertex counts per level, 10 * 4^L + 2.
[[nodiscard]] constexpr std::uint32_t icosphere_vertex_count(int level) noexcept {
  return 10u * (1u << (2 * level)) + 2u;
}
[[nodiscard]] constexpr std::uint32_t icosphere_triangle_count(int level) noexcept {
  return 20u * (1u << (2 * level));
}

struct Triangle {
  std::array<std::uint32_t, 3> v;  // counter-clockwise seen from outside
};

struct SphericalHit {
  std::uint32_t triangle = 0;
  std::array<std::uint32_t, 3> vertices{};
  // Barycentric weights (sum 1) of the point where the direction meets the triangle's plane.
  std::array<float, 3> weights{};
};

class Icosphere {
 public:
  static expected<Icosphere, Error> create(int level);

  [[nodiscard]] int level() const noexcept { return level_; }
  [[nodiscard]] std::span<const glm::vec3> vertices() const noexcept { return vertices_; }
  [[nodiscard]] std::span<const Triangle> triangles() const noexcept { return levels_.back(); }

  // Vertices joined to `v` by an edge (5 for the 12 original vertices, 6 for all others).
  [[nodiscard]] std::span<const std::uint32_t> vertex_neighbours(std::uint32_t v) const;
  // Triangles that have `v` as a corner.
  [[nodiscard]] std::span<const std::uint32_t> vertex_triangles(std::uint32_t v) const;
  // neighbour[i] shares the edge opposite corner i of triangle `t`.
  [[nodiscard]] const std::array<std::uint32_t, 3>& triangle_neighbours(std::uint32_t t) const;

  // The triangle `direction` (any length > 0) passes through. Constant time; no allocation.
  // `used_fallback`, when given, says whether the hierarchical search had to be used.
  [[nodiscard]] SphericalHit locate(const glm::vec3& direction,
                                    bool* used_fallback = nullptr) const noexcept;
  // Reference: tests every triangle. For tests and table checks only.
  [[nodiscard]] SphericalHit locate_brute_force(const glm::vec3& direction) const noexcept;

  // Cells per cube-map face edge of the lookup table, and the most candidates in any cell.
  [[nodiscard]] std::uint32_t table_resolution() const noexcept { return table_n_; }
  [[nodiscard]] std::uint32_t table_max_candidates() const noexcept { return table_max_; }
  // The table itself, for renderers that locate on a GPU: cell c's candidates are
  // table_triangles()[table_offsets()[c] .. table_offsets()[c + 1]); cells are numbered
  // (face * n + i) * n + j as in locate().
  [[nodiscard]] std::span<const std::uint32_t> table_offsets() const noexcept {
    return table_offsets_;
  }
  [[nodiscard]] std::span<const std::uint32_t> table_triangles() const noexcept {
    return table_triangles_;
  }
  // The finest level's edge-plane normals of triangle `t` (see EdgeNormals), as locate()
  // uses them: n[i] . d is corner i's unnormalised barycentric weight.
  [[nodiscard]] std::array<glm::vec3, 3> edge_normals(std::uint32_t t) const noexcept {
    const EdgeNormals& e = normals_.back()[t];
    return {e.n[0], e.n[1], e.n[2]};
  }

 private:
  // Per triangle, the three edge-plane normals n_i = v_{i+1} x v_{i+2}: d . n_i is the
  // (unnormalised) barycentric weight of corner i, >= 0 for all i when d is inside.
  struct EdgeNormals {
    glm::vec3 n[3];
  };

  Icosphere() = default;
  void build_adjacency();
  void build_table();
  [[nodiscard]] SphericalHit hit(std::uint32_t t, const glm::vec3& d) const noexcept;
  [[nodiscard]] SphericalHit locate_hierarchical(const glm::vec3& d) const noexcept;
  [[nodiscard]] std::uint32_t table_cell(const glm::vec3& d) const noexcept;

  int level_ = 0;
  std::vector<glm::vec3> vertices_;
  std::vector<std::vector<Triangle>> levels_;  // levels_[l][t]; children of t are 4t..4t+3
  std::vector<std::vector<EdgeNormals>> normals_;
  std::vector<std::uint32_t> neighbour_offsets_;
  std::vector<std::uint32_t> neighbours_;
  std::vector<std::uint32_t> vertex_triangle_offsets_;
  std::vector<std::uint32_t> vertex_triangles_;
  std::vector<std::array<std::uint32_t, 3>> triangle_neighbours_;
  std::uint32_t table_n_ = 0;
  std::uint32_t table_max_ = 0;
  std::vector<std::uint32_t> table_offsets_;  // per cell, into table_triangles_
  std::vector<std::uint32_t> table_triangles_;
};

}  // namespace lfr::lf
