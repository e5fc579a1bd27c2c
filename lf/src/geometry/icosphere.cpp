#include "lfr/lf/geometry/icosphere.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace lfr::lf {
namespace {

// The 12 vertices of an icosahedron: cyclic permutations of (0, +-1, +-phi).
std::vector<glm::dvec3> icosahedron_vertices() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<glm::dvec3> v = {
      {-1, phi, 0},  {1, phi, 0},  {-1, -phi, 0}, {1, -phi, 0}, {0, -1, phi},  {0, 1, phi},
      {0, -1, -phi}, {0, 1, -phi}, {phi, 0, -1},  {phi, 0, 1},  {-phi, 0, -1}, {-phi, 0, 1},
  };
  for (auto& p : v) {
    p = glm::normalize(p);
  }
  return v;
}

std::vector<Triangle> icosahedron_faces() {
  return {{{0, 11, 5}}, {{0, 5, 1}},  {{0, 1, 7}},   {{0, 7, 10}}, {{0, 10, 11}},
          {{1, 5, 9}},  {{5, 11, 4}}, {{11, 10, 2}}, {{10, 7, 6}}, {{7, 1, 8}},
          {{3, 9, 4}},  {{3, 4, 2}},  {{3, 2, 6}},   {{3, 6, 8}},  {{3, 8, 9}},
          {{4, 9, 5}},  {{2, 4, 11}}, {{6, 2, 10}},  {{8, 6, 7}},  {{9, 8, 1}}};
}

}  // namespace

expected<Icosphere, Error> Icosphere::create(int level) {
  if (level < 0 || level > kMaxIcosphereLevel) {
    return unexpected(Error::invalid_argument);
  }
  // Built in double precision, stored in float: the subdivision normalises every new
  // vertex, and doing that in float would let shared edges disagree in the last bit.
  std::vector<glm::dvec3> points = icosahedron_vertices();
  Icosphere s;
  s.level_ = level;
  s.levels_.push_back(icosahedron_faces());
  for (auto& t : s.levels_[0]) {
    // Counter-clockwise from outside: the face normal points away from the centre.
    const glm::dvec3 n =
        glm::cross(points[t.v[1]] - points[t.v[0]], points[t.v[2]] - points[t.v[0]]);
    if (glm::dot(n, points[t.v[0]]) < 0.0) {
      std::swap(t.v[1], t.v[2]);
    }
  }
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto [it, inserted] =
          midpoints.try_emplace(key, static_cast<std::uint32_t>(points.size()));
      if (inserted) {
        points.push_back(glm::normalize(points[a] + points[b]));
      }
      return it->second;
    };
    std::vector<Triangle> finer;
    finer.reserve(s.levels_[static_cast<std::size_t>(l)].size() * 4);
    for (const Triangle& t : s.levels_[static_cast<std::size_t>(l)]) {
      const std::uint32_t a = t.v[0];
      const std::uint32_t b = t.v[1];
      const std::uint32_t c = t.v[2];
      const std::uint32_t ab = midpoint(a, b);
      const std::uint32_t bc = midpoint(b, c);
      const std::uint32_t ca = midpoint(c, a);
      finer.push_back({{a, ab, ca}});
      finer.push_back({{b, bc, ab}});
      finer.push_back({{c, ca, bc}});
      finer.push_back({{ab, bc, ca}});
    }
    s.levels_.push_back(std::move(finer));
  }
  s.vertices_.reserve(points.size());
  for (const auto& p : points) {
    s.vertices_.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y),
                             static_cast<float>(p.z));
  }
  // Edge normals from the double-precision points, so adjacent triangles share them exactly.
  for (const auto& tris : s.levels_) {
    std::vector<EdgeNormals> normals;
    normals.reserve(tris.size());
    for (const Triangle& t : tris) {
      EdgeNormals e{};
      for (int i = 0; i < 3; ++i) {
        const glm::dvec3 n = glm::cross(points[t.v[static_cast<std::size_t>((i + 1) % 3)]],
                                        points[t.v[static_cast<std::size_t>((i + 2) % 3)]]);
        e.n[i] = glm::vec3(n);  // unnormalised: d . n_i is proportional to weight i
      }
      normals.push_back(e);
    }
    s.normals_.push_back(std::move(normals));
  }
  s.build_adjacency();
  s.build_table();
  return s;
}

void Icosphere::build_adjacency() {
  const auto n_vertices = vertices_.size();
  const auto& tris = levels_.back();
  // Vertex one-rings and incident triangles.
  std::vector<std::vector<std::uint32_t>> rings(n_vertices);
  std::vector<std::vector<std::uint32_t>> incident(n_vertices);
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> edge_owner;
  triangle_neighbours_.assign(tris.size(), {0, 0, 0});
  for (std::uint32_t t = 0; t < tris.size(); ++t) {
    for (std::size_t i = 0; i < 3; ++i) {
      const std::uint32_t a = tris[t].v[i];
      const std::uint32_t b = tris[t].v[(i + 1) % 3];
      rings[a].push_back(b);
      incident[a].push_back(t);
      // The edge a-b is opposite corner i+2.
      const auto [it, inserted] = edge_owner.try_emplace(std::minmax(a, b), t);
      if (!inserted) {
        const std::uint32_t u = it->second;
        triangle_neighbours_[t][(i + 2) % 3] = u;
        for (std::size_t j = 0; j < 3; ++j) {
          const std::uint32_t c = tris[u].v[(j + 1) % 3];
          const std::uint32_t d = tris[u].v[(j + 2) % 3];
          if (std::minmax(c, d) == std::minmax(a, b)) {
            triangle_neighbours_[u][j] = t;
          }
        }
      }
    }
  }
  auto flatten = [](const std::vector<std::vector<std::uint32_t>>& lists,
                    std::vector<std::uint32_t>& offsets, std::vector<std::uint32_t>& flat) {
    offsets.assign(1, 0);
    for (const auto& l : lists) {
      flat.insert(flat.end(), l.begin(), l.end());
      offsets.push_back(static_cast<std::uint32_t>(flat.size()));
    }
  };
  flatten(rings, neighbour_offsets_, neighbours_);
  flatten(incident, vertex_triangle_offsets_, vertex_triangles_);
}

std::span<const std::uint32_t> Icosphere::vertex_neighbours(std::uint32_t v) const {
  LFR_ASSERT(v < vertices_.size(), "vertex index out of range");
  return std::span(neighbours_)
      .subspan(neighbour_offsets_[v], neighbour_offsets_[v + 1] - neighbour_offsets_[v]);
}

std::span<const std::uint32_t> Icosphere::vertex_triangles(std::uint32_t v) const {
  LFR_ASSERT(v < vertices_.size(), "vertex index out of range");
  return std::span(vertex_triangles_)
      .subspan(vertex_triangle_offsets_[v],
               vertex_triangle_offsets_[v + 1] - vertex_triangle_offsets_[v]);
}

const std::array<std::uint32_t, 3>& Icosphere::triangle_neighbours(std::uint32_t t) const {
  LFR_ASSERT(t < triangle_neighbours_.size(), "triangle index out of range");
  return triangle_neighbours_[t];
}

}  // namespace lfr::lf
