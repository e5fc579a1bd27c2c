#include "lfr/lf/offline/mesh.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace lfr::lf {

glm::vec3 Texture::sample(const glm::vec2& uv) const noexcept {
  if (width == 0 || height == 0) {
    return glm::vec3(0.0f);
  }
  // Texel centres sit at (i + 0.5) / width.
  const float x = (uv.x - std::floor(uv.x)) * static_cast<float>(width) - 0.5f;
  const float y = (uv.y - std::floor(uv.y)) * static_cast<float>(height) - 0.5f;
  const float fx = std::floor(x);
  const float fy = std::floor(y);
  const float ax = x - fx;
  const float ay = y - fy;
  const auto wrap = [](float v, std::uint32_t n) {
    const auto i = static_cast<long>(v) % static_cast<long>(n);
    return static_cast<std::uint32_t>(i < 0 ? i + static_cast<long>(n) : i);
  };
  const std::uint32_t x0 = wrap(fx, width);
  const std::uint32_t x1 = wrap(fx + 1.0f, width);
  const std::uint32_t y0 = wrap(fy, height);
  const std::uint32_t y1 = wrap(fy + 1.0f, height);
  const auto texel = [&](std::uint32_t tx, std::uint32_t ty) {
    const std::size_t i = (std::size_t{ty} * width + tx) * 3;
    return glm::vec3(rgb[i], rgb[i + 1], rgb[i + 2]) * (1.0f / 255.0f);
  };
  const glm::vec3 top = texel(x0, y0) * (1.0f - ax) + texel(x1, y0) * ax;
  const glm::vec3 bottom = texel(x0, y1) * (1.0f - ax) + texel(x1, y1) * ax;
  return top * (1.0f - ay) + bottom * ay;
}

glm::vec3 Mesh::surface_colour(std::uint32_t t, float b1, float b2) const noexcept {
  const auto& tri = triangles[t];
  const float b0 = 1.0f - b1 - b2;
  const MeshMaterial& m = materials[triangle_materials[t]];
  if (m.texture >= 0 && !uvs.empty()) {
    const glm::vec2 uv = uvs[tri[0]] * b0 + uvs[tri[1]] * b1 + uvs[tri[2]] * b2;
    return textures[static_cast<std::size_t>(m.texture)].sample(uv);
  }
  if (!colours.empty()) {
    return colours[tri[0]] * b0 + colours[tri[1]] * b1 + colours[tri[2]] * b2;
  }
  return m.diffuse;
}

BoundingSphere Mesh::bounding_sphere() const noexcept {
  BoundingSphere s;
  if (positions.empty()) {
    return s;
  }
  // Ritter: start from an approximately farthest pair, then grow to include outliers.
  const auto farthest = [&](const glm::vec3& from) {
    std::size_t best = 0;
    float best_d = -1.0f;
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const float d = glm::distance(from, positions[i]);
      if (d > best_d) {
        best_d = d;
        best = i;
      }
    }
    return positions[best];
  };
  const glm::vec3 a = farthest(positions[0]);
  const glm::vec3 b = farthest(a);
  s.centre = (a + b) * 0.5f;
  s.radius = glm::distance(a, b) * 0.5f;
  for (const glm::vec3& p : positions) {
    const float d = glm::distance(p, s.centre);
    if (d > s.radius) {
      const float grown = (s.radius + d) * 0.5f;
      s.centre += (p - s.centre) * ((grown - s.radius) / d);
      s.radius = grown;
    }
  }
  // Float rounding must not leave a vertex a hair outside.
  s.radius *= 1.0f + 1e-5f;
  return s;
}

bool Mesh::is_consistent() const noexcept {
  if (materials.empty() || triangle_materials.size() != triangles.size()) {
    return false;
  }
  if ((!uvs.empty() && uvs.size() != positions.size()) ||
      (!colours.empty() && colours.size() != positions.size())) {
    return false;
  }
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (std::uint32_t v : triangles[t]) {
      if (v >= positions.size()) {
        return false;
      }
    }
    if (triangle_materials[t] >= materials.size()) {
      return false;
    }
  }
  for (const auto& m : materials) {
    if (m.texture >= static_cast<int>(textures.size())) {
      return false;
    }
  }
  for (const auto& tex : textures) {
    if (tex.rgb.size() != std::size_t{tex.width} * tex.height * 3) {
      return false;
    }
  }
  return true;
}

}  // namespace lfr::lf
